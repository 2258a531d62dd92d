# expect: validate 2 "vehicles[0].target" "within the capture radius"
name: start_within_capture_radius
description: >
  A target 1 m from its start, inside the default capture radius (1% of the diagonal): the plan flew a loop while the simulator counted the vehicle arrived at once.
field: {x_min: 0, y_min: 0, x_max: 200, y_max: 100}
vehicles:
  - {id: A, start: [10, 10], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [11, 10]}
