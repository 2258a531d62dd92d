#!/usr/bin/env bash
# Regenerates results/: runs each experiment file and writes its summary.md, results.csv,
# runs.jsonl and figures under results/NAME/.
#
#   bash scripts/run_experiments.sh                 # every experiment, replacing old results
#   bash scripts/run_experiments.sh scaling         # only the named ones
#   bash scripts/run_experiments.sh completeness    # refusals by regime and reason (refusals.md)
#   bash scripts/run_experiments.sh replay          # the replay frame-rate table (needs chromium)
#   bash scripts/run_experiments.sh cluster         # cases per second under mpirun (MPI build)
#   RESUME=1 bash scripts/run_experiments.sh        # finish interrupted runs instead of replacing
#   JOBS=4 CTI=build-asan/experiments/cti bash scripts/run_experiments.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cti=${CTI:-build/experiments/cti}
if [ ! -x "$cti" ]; then
  bash scripts/build.sh
fi
jobs=${JOBS:-$(nproc)}
mode=--force
if [ "${RESUME:-0}" = 1 ]; then
  mode=--resume
fi
names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  names=(magicc_lab latency_vs_speed centralized_vs_decoupled completeness transitions road_graph_repair scaling tail_tolerance large_mission network network_closed_loop replay cluster)
fi
for name in "${names[@]}"; do
  echo "== $name"
  if [ "$name" = replay ]; then  # not an experiment file: the replay frame-rate measurement
    python3 scripts/replay_frame_rate.py --cti "$cti" --out results/replay
    continue
  fi
  if [ "$name" = cluster ]; then  # not an experiment file: throughput under mpirun
    python3 scripts/mpi_throughput.py --cti "$cti" --out results/cluster
    continue
  fi
  "$cti" run "experiments/configs/$name.yaml" --out "results/$name" --jobs "$jobs" "$mode"
  if [ "$name" = completeness ]; then  # the refusals by reason, and the two planners paired
    python3 scripts/refusal_reasons.py results/completeness --by planner.fallback_search planner.allow_extension \
      generator.psi_dot_max --pair "planner.fallback_search,planner.allow_leaving_field"
  fi
  if [ "$name" = road_graph_repair ]; then  # the same for the two road graphs
    python3 scripts/refusal_reasons.py results/road_graph_repair --by planner.repair_edges \
      generator.lethal_radius_spread planner.allow_extension --pair planner.repair_edges
  fi
done
