#!/usr/bin/env bash
# Sets up, builds and runs the main job: the paper's experiment (magicc_lab).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/experiments/cti validate experiments/scenarios/magicc_lab.yaml
./build/experiments/cti paths experiments/scenarios/magicc_lab.yaml
