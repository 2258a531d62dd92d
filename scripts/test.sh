#!/usr/bin/env bash
# Sets up, builds and runs every test: the ctest suites, the installed-package check, then
# `pip install .` into a fresh virtual environment with the Python tests run there, and the
# documentation built with warnings as errors.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
bash scripts/check_install.sh
bash scripts/check_wheel.sh
bash scripts/build_docs.sh
