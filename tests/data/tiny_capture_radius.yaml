# expect: validate 2 "vehicles[0].capture_radius" "1e-4 field diagonals"
name: tiny_capture_radius
description: >
  A capture radius of 1e-300 m: no vehicle ever comes that close, so none arrives.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
  - {id: T2, position: [6, 3], lethal_radius: 0.5}
  - {id: T3, position: [14, 7], lethal_radius: 0.5}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 9], capture_radius: 1e-300}
  - {id: B, start: [1, 9], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 1]}
