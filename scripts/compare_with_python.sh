#!/usr/bin/env bash
# Side-by-side speed against the plain-Python reference pipeline of
# experiments/benchmarks/python_reference (scipy Voronoi, networkx Yen, numpy exposure, on
# waypoint polylines): the same random scenarios, each planner run as a whole process,
# alternating, RUNS times each; the table gives medians of wall time and their ratio. Needs
# python3-numpy python3-scipy python3-networkx python3-yaml (apt) and a built cti.
#
#   bash scripts/compare_with_python.sh                    # writes results/python_comparison.md
#   RUNS=5 SIZES="100x3 2000x3" bash scripts/compare_with_python.sh
set -euo pipefail
cd "$(dirname "$0")/.."
ref=experiments/benchmarks/python_reference
cti=${CTI:-build/experiments/cti}
runs=${RUNS:-3}
sizes=${SIZES:-"100x3 500x3 2000x3"}
out=${OUT:-results/python_comparison.md}
py=/usr/bin/python3
[ -x "$cti" ] || bash scripts/build.sh
"$py" -c 'import numpy, scipy, networkx, yaml' 2>/dev/null || {
  echo "compare_with_python: needs python3-numpy python3-scipy python3-networkx python3-yaml (apt-get install them)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
now_ms() { date +%s%N | awk '{printf "%.1f", $1 / 1e6}'; }
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
{
  echo "# cti against a plain-Python reference pipeline"
  echo
  echo "$("$cti" --version | head -1), host $(hostname), $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)."
  echo "Scenarios from \`$ref/make_scenario.py --seed 1\`; each planner run $runs times as a whole"
  echo "process, alternating; medians of wall time (\`bash scripts/compare_with_python.sh\`). The"
  echo "reference ($ref/reference_pipeline.py) plans on waypoint polylines (no start turn,"
  echo "no corner transitions, no loiter loops) with the three-point exposure rule; cti plans on the"
  echo "flown trajectories with exact exposures, so its theta* and team cost differ a little."
  echo
  echo "| threats x vehicles | cti ms | reference ms | reference / cti | cti theta* s | reference theta* s |"
  echo "|---|---:|---:|---:|---:|---:|"
} > "$work/table.md"
for size in $sizes; do
  n=${size%x*}; v=${size#*x}
  s="$work/s_$size.yaml"
  "$py" "$ref/make_scenario.py" --threats "$n" --vehicles "$v" --seed 1 --out "$s"
  : > "$work/cti_$size"; : > "$work/ref_$size"
  for ((i = 0; i < runs; ++i)); do
    t0=$(now_ms); "$cti" plan "$s" --json "$work/plan_$size.json" > /dev/null; t1=$(now_ms)
    echo "$t1 - $t0" | bc >> "$work/cti_$size"
    t0=$(now_ms); "$py" "$ref/reference_pipeline.py" "$s" > "$work/ref_$size.out"; t1=$(now_ms)
    echo "$t1 - $t0" | bc >> "$work/ref_$size"
  done
  c=$(median < "$work/cti_$size"); p=$(median < "$work/ref_$size")
  ct=$("$py" -c "import json,sys; print('%.3f' % json.load(open(sys.argv[1]))['tot'])" "$work/plan_$size.json")
  pt=$("$py" -c "import json,sys; print('%.3f' % json.load(open(sys.argv[1]))['theta'])" "$work/ref_$size.out")
  printf '| %s x %s | %.0f | %.0f | %.1f | %s | %s |\n' "$n" "$v" "$c" "$p" "$(echo "$p / $c" | bc -l)" "$ct" "$pt" >> "$work/table.md"
done
mkdir -p "$(dirname "$out")"
cp "$work/table.md" "$out.tmp" && mv "$out.tmp" "$out"
cat "$out"
