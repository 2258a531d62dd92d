# Run: cti run experiments/configs/centralized_vs_decoupled.yaml --out results/centralized_vs_decoupled
name: centralized_vs_decoupled
description: >
  The decoupled method (each vehicle sends only its coordination function) against one
  centralized planner that searches every combination of the vehicles' candidate paths with
  Ipopt (centralized-enum) and one that optimises all waypoints, speeds and the TOT jointly
  (centralized-trajectory). Random missions with 2 to 6 vehicles and 5 or 10 candidate paths
  each, five seeds per size. Over the same candidates the enumeration must find the decoupled
  optimum (the decomposition is exact): the cost difference measures agreement, the time ratio
  what the exact joint search costs as k^N grows, the bytes what each sends over the network.
generator: {field: [100, 100], threats: 30, vehicles: 3, speed: [1.0, 1.3], speed_spread: 0.1,
            psi_dot_max: 1.0, lethal_radius: 2.0}
mode: plan
formulations: [decoupled, centralized-enum, centralized-trajectory]
sweep:
  generator.vehicles: [2, 3, 4, 5, 6]
  planner.k: [5, 10]
seeds: 5
metrics: [team_cost, tot_s, plan_ms, coordination_ms, communication_bytes, solver_calls]
versus: {baseline: decoupled, ratio: [plan_ms, communication_bytes], relative_difference: [team_cost, tot_s]}
figures:
  - {name: plan_time, title: "Plan time against team size", x: generator.vehicles, y: plan_ms, log_y: true}
  - {name: communication, title: "Bytes communicated against team size", x: generator.vehicles, y: communication_bytes, log_y: true}
