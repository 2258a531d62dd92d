#!/usr/bin/env bash
# Checks `pip install .` the way a researcher uses it: into a fresh virtual environment (with
# the system's site packages, for NumPy and matplotlib: these machines reach no package index),
# offline, through cti's own build backend (pyproject.toml). Then the installed `cti` command
# is on the environment's PATH, the Python tests (tests/python, the fast ones) pass against
# the installed package and program, and its `cti run` draws figures; `python -m build --wheel` makes a wheel that installs
# into a second environment and plans the lab mission as the first does.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
python=${CTI_WHEEL_PYTHON:-/usr/bin/python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$python" -m venv --system-site-packages "$work/venv"
"$work/venv/bin/pip" install --no-index --quiet "$src"
cd "$work"
PATH="$work/venv/bin:$PATH"
[ "$(command -v cti)" = "$work/venv/bin/cti" ] || { echo "check_wheel: cti is not on the environment's PATH" >&2; exit 1; }
cti --version
venv/bin/python - "$work/venv" <<'PY'
import inspect, sys, cti
assert cti.__file__.startswith(sys.argv[1]), f"cti imported from {cti.__file__}, not the environment"
assert "progress" in inspect.signature(cti.run_experiment).parameters
print(f"check_wheel: cti {cti.__version__} from {cti.__file__}")
PY
# The Python tests against the installed package and its program (not the build tree's).
env -u PYTHONPATH CTI_SOURCE_DIR="$src" CTI_BINARY="$work/venv/bin/cti" MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1 \
  venv/bin/python -m pytest -q -p no:cacheprovider -m "not slow" "$src/tests/python" \
  --ignore="$src/tests/python/test_figures.py" --ignore="$src/tests/python/run_pytest.py"

# `cti run` draws its publication figures with the environment's interpreter and the wheel's
# cti.figures (palette included).
env -u PYTHONPATH -u CTI_PYTHON cti run "$src/scripts/figures_smoke.yaml" --out "$work/tiny" --jobs 2 > "$work/tiny.log" 2>&1 || {
  cat "$work/tiny.log" >&2; exit 1; }
[ -s "$work/tiny/figures/cost.png" ] || { cat "$work/tiny.log" >&2; echo "check_wheel: cti run drew no figures" >&2; exit 1; }
echo "check_wheel: cti run in the environment: $(grep '^figures: ' "$work/tiny.log")"

# A wheel, built where the first install built (incremental), installed into a second environment.
(cd "$src" && "$python" -m build --wheel --outdir "$work/dist" >"$work/build.log" 2>&1) || {
  tail -40 "$work/build.log" >&2; echo "check_wheel: python -m build --wheel failed" >&2; exit 1; }
wheel=$(echo "$work"/dist/cti-*.whl)
"$python" -m venv --system-site-packages "$work/venv2"
"$work/venv2/bin/pip" install --no-index --quiet "$wheel"
a=$("$work/venv/bin/cti" plan "$src/experiments/scenarios/magicc_lab.yaml" --json - 2>/dev/null | "$python" -c 'import json,sys; print(json.load(sys.stdin)["tot"])')
b=$("$work/venv2/bin/python" -c 'import sys, cti; print(repr(cti.plan(sys.argv[1]).tot))' "$src/experiments/scenarios/magicc_lab.yaml")
[ "$a" = "$b" ] || { echo "check_wheel: the wheel's module plans TOT $b, the first installation's program $a" >&2; exit 1; }
echo "check_wheel: $(basename "$wheel") installs and plans theta* = $b s, as the pip install's cti program"
