#!/usr/bin/env bash
# Sets up, builds and runs the main job: the paper's experiment (magicc_lab), closed loop with
# pop-up threats and three latency models. Results go to out/magicc_lab (summary.md, figures,
# cases/*/replay.html); scripts/run_experiments.sh regenerates the committed copies under results/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/experiments/cti validate experiments/scenarios/magicc_lab.yaml
./build/experiments/cti run experiments/configs/magicc_lab.yaml --out out/magicc_lab --force
echo "main job done: see out/magicc_lab/summary.md; open out/magicc_lab/cases/latency-7.5/replay.html in a browser to watch the flight"
