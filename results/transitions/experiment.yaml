# Run: cti run experiments/configs/transitions.yaml --out results/transitions
name: transitions
description: >
  The paper's three corner transitions on random missions: length-matched (the default:
  each corner as long as the leg pieces it cuts off, so the flown path is as long as the
  waypoint path; a corner that crowds its leg shrinks), the same with the joint fit of crowded
  corners (planner.joint_fit: bounded least squares over the corners around each crowded run,
  Ceres, so that the length still matches), the inscribed arc (the shortest) and the
  transition through the waypoint (the longest). 30 and 300 threats in a 100 m field (mean
  spacing 18.3 and 5.8 m), turn radius 1.83 and 5.5 m, lethal radius 4.57 m / 1.45 m
  (a quarter of the spacing), speeds 1.0-1.3 m/s, extension on. Metrics: team cost,
  exposure, TOT, plan time and the vehicles whose flown path is length-matched.
generator: {field: [100, 100], threats: 30, vehicles: 3, speed: [1.0, 1.3], psi_dot_max: 0.71,
            lethal_radius: 4.57, k: 10}
mode: plan
formulations: [decoupled]
sweep:
  "planner.transitions, planner.joint_fit":
    - [length_matched, false]
    - [length_matched, true]
    - [inscribed, false]
    - [through_waypoint, false]
  "generator.threats, generator.lethal_radius":
    - [30, 4.57]
    - [300, 1.45]
  # turn radius 1.83 and 5.5 m at v_max = 1.3 m/s
  generator.psi_dot_max: [0.71, 0.237]
seeds: 10
group_by: [planner.transitions, planner.joint_fit, generator.threats, generator.psi_dot_max]
metrics: [team_cost, team_exposure, tot_s, length_matched_vehicles, plan_ms, coordination_ms]
