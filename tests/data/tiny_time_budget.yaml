# expect: plan 3 "planner.time_budget_s" "road graph"
# expect: simulate 3 "planner.time_budget_s"
name: tiny_time_budget
description: >
  A planning time budget of 1 ns: planning stops at its first check, in the road graph.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
  - {id: T2, position: [6, 3], lethal_radius: 0.5}
  - {id: T3, position: [14, 7], lethal_radius: 0.5}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 9]}
  - {id: B, start: [1, 9], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 1]}
planner: {time_budget_s: 1e-9}
