# expect: validate 2 "planner.transitions" "'length_matched', 'inscribed' or 'through_waypoint'" "fillet"
name: unknown_transition
description: >
  A corner transition the planner does not know; the error names the key and the three it does.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 20}
planner: {transitions: fillet}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 1]}
