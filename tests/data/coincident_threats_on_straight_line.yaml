# expect: plan 0
# expect: simulate 0 hits=0
name: coincident_threats_on_straight_line
description: >
  Five threats at one point on the straight line, with different lethal radii.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 0.4}
  - {id: T2, position: [10, 5], lethal_radius: 0.6}
  - {id: T3, position: [10, 5], lethal_radius: 0.8}
  - {id: T4, position: [10, 5], lethal_radius: 1}
  - {id: T5, position: [10, 5], lethal_radius: 1.2}
vehicles:
  - {id: A, start: [1, 5], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 5]}
  - {id: B, start: [1, 2], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 8]}
