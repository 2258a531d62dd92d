# expect: validate 2 ":15:" "vehicles[0].v_max" "duplicate key (first given on line 14)"
name: duplicate_key
description: >
  The same key twice in one mapping: one of the values would be silently lost.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
  - {id: T2, position: [6, 3], lethal_radius: 0.5}
  - {id: T3, position: [14, 7], lethal_radius: 0.5}
vehicles:
  - id: A
    start: [1, 1]
    v_min: 1.0
    v_max: 1.5
    v_max: 3.0
    psi_dot_max_deg: 60
    target: [19, 9]
