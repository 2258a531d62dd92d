# Run: cti run experiments/configs/scaling.yaml --out results/scaling
name: scaling
description: >
  How the decoupled planner's time and memory grow with the number of threats and vehicles,
  stage by stage (road graph, k-best paths, coordination, trajectories, plan check) and in
  total, on random missions at one threat density (one threat per 0.1 km^2, about 316 m apart:
  the field is 3.2 km wide at 100 threats and 100 km at 100,000), UAVs at 20-26 m/s and
  20 deg/s (turn radius 75 m), each target level with its start: 100 to 100,000 threats, 3 to
  300 vehicles (the largest fields with the smaller teams only), k = 10, five seeds per size (groups of fewer than five get min-max bars).
  One case at a time (so that each case's peak memory, peak_mb, is its own), every core for
  the case's per-vehicle work. Exposure sums use the default tail tolerance (1e-4). The growth
  rate is the slope of a log-log fit. check_ms is the plan checked on its trajectories, part of
  plan_ms. The capture radius is 20 m (the default, 1 % of the field's diagonal, would cut
  paths short hundreds of metres before their targets in the large fields).
generator: {field: [10000, 10000], threats: 1000, vehicles: 3, speed: [20, 26], crossing: straight,
            psi_dot_max_deg: 20, lethal_radius: 10, k: 10}
mode: plan
set:
  vehicles[*].capture_radius: 20
formulations: [decoupled]
sweep:
  "generator.threats, generator.field":
    - [100, [3162, 3162]]
    - [300, [5477, 5477]]
    - [1000, [10000, 10000]]
    - [3000, [17321, 17321]]
    - [10000, [31623, 31623]]
    - [30000, [54772, 54772]]
    - [100000, [100000, 100000]]
  generator.vehicles: [3, 10, 30, 100, 300]
exclude:
  - {generator.threats: 10000, generator.vehicles: 300}
  - {generator.threats: 30000, generator.vehicles: [30, 100, 300]}
  - {generator.threats: 100000, generator.vehicles: [10, 30, 100, 300]}
seeds: 5
max_jobs: 1
group_by: [generator.threats, generator.vehicles]
metrics: [plan_ms, graph_ms, paths_ms, coordination_ms, trajectory_ms, check_ms, peak_mb, team_cost]
growth:
  - {x: generator.threats, metrics: [plan_ms, graph_ms, paths_ms, coordination_ms, trajectory_ms, peak_mb]}
  - {x: generator.vehicles, metrics: [plan_ms, graph_ms, paths_ms, coordination_ms, trajectory_ms, peak_mb]}
figures:
  - {name: plan_time_threats, title: "Plan time against threats, per team size", x: generator.threats, y: plan_ms, log_x: true, log_y: true}
  - {name: graph_time_threats, title: "Road-graph time against threats", x: generator.threats, y: graph_ms, log_x: true, log_y: true}
  - {name: paths_time_threats, title: "k-best paths time against threats", x: generator.threats, y: paths_ms, log_x: true, log_y: true}
  - {name: plan_time_vehicles, title: "Plan time against team size, per threat count", x: generator.vehicles, y: plan_ms, log_x: true, log_y: true}
  - {name: peak_memory_threats, title: "Peak memory against threats, per team size", x: generator.threats, y: peak_mb, log_x: true, log_y: true}
