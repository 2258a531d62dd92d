# expect: validate 2 "planner" "duplicate key (first given on line 5)"
name: duplicate_section
description: >
  The planner section twice: the second would be silently ignored.
planner: {k: 3}
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
planner: {k: 20}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
  - {id: T2, position: [6, 3], lethal_radius: 0.5}
  - {id: T3, position: [14, 7], lethal_radius: 0.5}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 9]}
  - {id: B, start: [1, 9], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 1]}
