# The MPI test's small experiment (tests/cluster/test_mpi_run.py): the MAGICC Lab mission flown
# at two speeds and two latencies, three noise seeds each; the representative cases at three
# times the speed draw a map and write their flight, so figures travel from the ranks too.
name: cluster_sweep
scenario: ../../experiments/scenarios/magicc_lab.yaml
mode: simulate
formulations: [decoupled]
set:
  simulation.position_noise_std: 0.005
sweep:
  simulation.speed_scale: [1, 3]
  simulation.latency: [none, 5]
seeds: 3
# The wall-time metrics are listed so that summary.md marks them: the test leaves them out.
metrics: [tot_spread_s, hits, all_arrived, min_threat_distance, replans, planner_ms_initial, planner_ms_mean, planner_ms_max]
case_figures: {kinds: [map], where: {simulation.speed_scale: 3}}
