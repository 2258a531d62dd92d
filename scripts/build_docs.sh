#!/usr/bin/env bash
# Builds the documentation (docs/, Sphinx with MyST Markdown) into build/docs, warnings as
# errors. The Python API pages import the module built by scripts/build.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/docs}
/usr/bin/python3 -m sphinx -W --keep-going -q -b html docs "$out"
echo "docs: $out/index.html"
