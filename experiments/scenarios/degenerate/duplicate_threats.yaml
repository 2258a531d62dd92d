name: duplicate_threats
description: >
  Degenerate case: several threats at the same positions (a common result of merging two
  intelligence reports). Duplicated sites collapse in the triangulation; their exposures
  still add up.
field: {x_min: 0, y_min: 0, x_max: 10, y_max: 10}
threats:
  - {id: T1, position: [3, 3], lethal_radius: 0.4}
  - {id: T1b, position: [3, 3], lethal_radius: 0.4}
  - {id: T2, position: [7, 4], lethal_radius: 0.4}
  - {id: T2b, position: [7, 4], lethal_radius: 0.4}
  - {id: T3, position: [5, 7], lethal_radius: 0.4}
  - {id: T3b, position: [5, 7], lethal_radius: 0.4}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 45, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [9, 9]}
