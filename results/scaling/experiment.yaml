# Run: cti run experiments/configs/scaling.yaml --out results/scaling
name: scaling
description: >
  How the decoupled planner's time grows with the number of threats and vehicles, stage by
  stage (road graph, k-best paths, coordination, trajectories) and in total, on random
  missions in a 10 km x 10 km field (UAVs at 20-26 m/s, 20 deg/s, each target level with its
  start so that no path needs a detour): 100 to 10,000 threats, 3 to 100 vehicles, k = 10, two
  seeds per size, on every core (per-vehicle work runs in parallel; two cases at a time). The
  growth rate is the slope of a log-log fit. check_ms is the plan checked on its trajectories,
  part of plan_ms. The capture radius is 20 m (the default, 1 % of the field's diagonal, would
  be 141 m: paths that pass that close to their targets before their ends are cut short there).
generator: {field: [10000, 10000], threats: 100, vehicles: 3, speed: [20, 26], crossing: straight,
            psi_dot_max_deg: 20, lethal_radius: 10, k: 10}
mode: plan
set:
  vehicles[*].capture_radius: 20
formulations: [decoupled]
sweep:
  generator.threats: [100, 300, 1000, 3000, 10000]
  generator.vehicles: [3, 10, 30, 100]
seeds: 2
metrics: [plan_ms, graph_ms, paths_ms, coordination_ms, trajectory_ms, check_ms, communication_bytes, team_cost]
growth:
  - {x: generator.threats, metrics: [plan_ms, graph_ms, paths_ms, coordination_ms, trajectory_ms]}
  - {x: generator.vehicles, metrics: [plan_ms, graph_ms, paths_ms, coordination_ms, trajectory_ms]}
figures:
  - {name: plan_time_threats, title: "Plan time against threats, per team size", x: generator.threats, y: plan_ms, log_x: true, log_y: true}
  - {name: graph_time_threats, title: "Road-graph time against threats", x: generator.threats, y: graph_ms, log_x: true, log_y: true}
  - {name: paths_time_threats, title: "k-best paths time against threats", x: generator.threats, y: paths_ms, log_x: true, log_y: true}
  - {name: plan_time_vehicles, title: "Plan time against team size, per threat count", x: generator.vehicles, y: plan_ms, log_x: true, log_y: true}
