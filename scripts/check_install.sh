#!/usr/bin/env bash
# Checks the installed package the way a downstream project uses it: installs build/ into a
# temporary prefix, checks that the public headers include no CGAL, Ceres, Ipopt, NLopt,
# yaml-cpp or CLI11 header, builds tests/consumer against the prefix with find_package(cti)
# and plans a shipped scenario with it; imports the installed Python package (when the build
# has it) from the prefix alone and plans the same scenario with it; runs an experiment with
# the installed program, which draws its figures with the installed cti.figures; then configures
# tests/consumer embedding cti with add_subdirectory and a Debug parent (configure only: it
# checks the parent's build type).
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)

cmake --install build --prefix "$work/prefix" >/dev/null
if grep -rEn '#include [<"](CGAL|ceres|coin|IpIpopt|nlopt|yaml-cpp|yaml\.h|CLI)' "$work/prefix/include"; then
  echo "check_install: a public header includes a heavy third-party header (above)" >&2
  exit 1
fi
cmake -S tests/consumer -B "$work/consumer" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
out=$("$work/consumer/plan_scenario" experiments/scenarios/magicc_lab.yaml)
echo "$out"
grep -q '^theta\* = ' <<<"$out"

cache_value() { sed -n "s/^$1:[A-Z]*=//p" build/CMakeCache.txt; }
if [ "$(cache_value CTI_BUILD_PYTHON)" = ON ]; then
  site="$work/prefix/$(cache_value CTI_PYTHON_INSTALL_DIR)"
  python=$(cache_value Python_EXECUTABLE)
  scenario="$PWD/experiments/scenarios/magicc_lab.yaml"
  module=$(echo "$site"/cti/_cti*.so)
  # The installed module loads the installed libraries, not the build tree's.
  if ldd "$module" | grep 'libcti_' | grep -v "=> $work/prefix/"; then
    echo "check_install: the installed Python module links cti libraries outside the prefix (above)" >&2
    exit 1
  fi
  py_out=$(cd "$work" && PYTHONPATH="$site" "$python" -c '
import sys, cti
assert cti.__file__.startswith(sys.argv[1]), cti.__file__
print(f"python: theta* = {cti.plan(sys.argv[2]).tot:.3f} s")' "$site" "$scenario")
  echo "$py_out"
  # The same plan as the C++ consumer's.
  [ "${py_out#python: }" = "$(grep '^theta\* = ' <<<"$out" | sed 's/,.*//')" ] || {
    echo "check_install: the installed Python package plans another theta* than the consumer" >&2
    exit 1
  }
fi
# The installed program draws its publication figures with the installed cti.figures (and its
# palette), when Python has matplotlib.
if /usr/bin/python3 -c 'import matplotlib, pandas, scipy' 2>/dev/null; then
  smoke="$PWD/scripts/figures_smoke.yaml"
  (cd "$work" && CTI_PYTHON=/usr/bin/python3 "$work/prefix/bin/cti" run "$smoke" --out run --jobs 2) > "$work/run.log" 2>&1 || {
    cat "$work/run.log" >&2; exit 1; }
  [ -s "$work/run/figures/cost.png" ] && grep -q '^figures: ' "$work/run.log" || {
    cat "$work/run.log" >&2; echo "check_install: the installed cti run drew no publication figures" >&2; exit 1; }
  echo "installed cti run: $(grep '^figures: ' "$work/run.log")"
fi
# CGAL's Debug performance notice is expected here; show the log only on failure.
if ! cmake -S tests/consumer -B "$work/embed" "${generator[@]}" -DCMAKE_BUILD_TYPE=Debug \
  -DCTI_EMBED_SOURCE="$PWD" >"$work/embed.log" 2>&1; then
  cat "$work/embed.log" >&2
  exit 1
fi
echo "check_install: passed (installed package builds and plans, from C++ and from Python; embedding keeps the parent's build type)"
