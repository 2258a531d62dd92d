# Cases per second under mpirun (scripts/mpi_throughput.py): 48 closed-loop flights of five UAVs
# through 1,000 threats on a 10 km field, about 0.4 s each.
name: throughput_simulate
generator: {field: [10000, 10000], threats: 1000, vehicles: 5, speed: [20, 26], crossing: straight,
            psi_dot_max_deg: 20, lethal_radius: 10, k: 10}
mode: simulate
set:
  vehicles[*].capture_radius: 20
formulations: [decoupled]
seeds: 48
metrics: [tot_spread_s, hits, all_arrived, planner_ms_initial]
