# expect: validate 2 "threats[1].position" "field diagonals"
name: threat_far_away
description: >
  A threat at x = 1e308: beyond reach of any computation on the field's scale.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
  - {id: T2, position: [1e308, 5], lethal_radius: 1}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 9]}
  - {id: B, start: [1, 9], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 1]}
