#!/usr/bin/env bash
# Sets up, builds and runs every test: the ctest suites, then the installed-package check.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
bash scripts/check_install.sh
