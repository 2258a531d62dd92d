#!/usr/bin/env bash
# Plan time of this checkout against another commit, side by side: both built alike (Release,
# no tests, Python or MPI) in worktrees under ${WORK:-/tmp/cti-side-by-side}, then `cti plan
# SCENARIO --json` of each binary in turn, RUNS times, and the medians of the plan's own
# timing_ms.total (one process per plan: a cold plan, as a user of `cti plan` sees it). The
# team costs are printed too, since a plan that changed does different work.
#
#   bash scripts/plan_time_side_by_side.sh 5b0a00d
#   RUNS=11 bash scripts/plan_time_side_by_side.sh 5b0a00d my_scenario.yaml
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: $0 REVISION [SCENARIO...]" >&2; exit 2; }
other=$(git rev-parse --short "$1"); shift
scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=(experiments/scenarios/magicc_lab.yaml)
runs=${RUNS:-61}
work=${WORK:-/tmp/cti-side-by-side}
py=/usr/bin/python3
mkdir -p "$work"

build() {  # build REVISION DIR: the cti program of REVISION in worktree DIR
  local rev=$1 dir=$2
  if [ ! -d "$dir" ]; then git worktree add -f --detach "$dir" "$rev" > /dev/null; fi
  git -C "$dir" checkout -q --detach "$rev"
  cmake -S "$dir" -B "$dir/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCTI_BUILD_TESTS=OFF \
    -DCTI_BUILD_BENCHMARKS=OFF -DCTI_BUILD_PYTHON=OFF -DCTI_WITH_MPI=OFF \
    -DCMAKE_CXX_COMPILER_LAUNCHER=ccache > "$dir.log" 2>&1
  cmake --build "$dir/build" --target cti >> "$dir.log" 2>&1 || { echo "build of $rev failed: $dir.log" >&2; exit 1; }
}
here=$(git rev-parse --short HEAD)
[ -z "$(git status --porcelain --untracked-files=no)" ] || echo "note: uncommitted changes are not measured ($here is)" >&2
build "$here" "$work/this"
build "$other" "$work/other"

for sc in "${scenarios[@]}"; do
  : > "$work/t_this"; : > "$work/t_other"
  for _ in $(seq "$runs"); do
    for k in this other; do
      "$work/$k/build/experiments/cti" plan "$sc" --json "$work/j_$k.json" > /dev/null
      "$py" -c "import json,sys; j=json.load(open(sys.argv[1])); print(j['timing_ms']['total'], j['team_cost'])" \
        "$work/j_$k.json" >> "$work/t_$k"
    done
  done
  "$py" - "$sc" "$runs" "$here" "$other" "$work" <<'PY'
import statistics, sys
sc, runs, here, other, work = sys.argv[1:]
rows = {k: [l.split() for l in open(f"{work}/t_{k}")] for k in ("this", "other")}
t = {k: statistics.median(float(r[0]) for r in v) for k, v in rows.items()}
print(f"{sc}: {runs} runs each, median plan time {here} {t['this']:.3f} ms, {other} {t['other']:.3f} ms, "
      f"ratio {t['this'] / t['other']:.3f}; team cost {rows['this'][0][1]} against {rows['other'][0][1]}")
PY
done
