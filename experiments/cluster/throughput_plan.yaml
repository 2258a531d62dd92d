# Cases per second under mpirun (scripts/mpi_throughput.py): 480 short plan cases, random
# missions of 3 UAVs through 100 threats on a 3.2 km field (the smallest size of scaling.yaml),
# a few tens of milliseconds each, so that the hand-out's own cost shows.
name: throughput_plan
generator: {field: [3162, 3162], threats: 100, vehicles: 3, speed: [20, 26], crossing: straight,
            psi_dot_max_deg: 20, lethal_radius: 10, k: 10}
mode: plan
set:
  vehicles[*].capture_radius: 20
formulations: [decoupled]
seeds: 480
metrics: [plan_ms, team_cost]
