# expect: validate 2 ":9:" "not valid UTF-8"
name: invalid_utf8_id
description: A vehicle id with a byte that is not UTF-8; it failed in the JSON writer after the plan table was printed.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
  - {id: T2, position: [6, 3], lethal_radius: 0.5}
vehicles:
  - {id: "Aÿ", start: [1, 1], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 9]}
