# The MPI fault tests' experiment (tests/cluster/test_mpi_run.py): 40 closed-loop flights of
# five UAVs through 1,000 threats, about 0.4 s each, long enough that a rank can be killed while
# cases are running.
name: cluster_long_sweep
generator: {field: [10000, 10000], threats: 1000, vehicles: 5, speed: [20, 26], crossing: straight,
            psi_dot_max_deg: 20, lethal_radius: 10, k: 10}
mode: simulate
set:
  vehicles[*].capture_radius: 20
formulations: [decoupled]
seeds: 40
# The wall-time metrics are listed so that summary.md marks them: the test leaves them out.
metrics: [tot_spread_s, hits, all_arrived, min_threat_distance, planner_ms_initial, planner_ms_mean, planner_ms_max]
