# expect: validate 0 ":7:" "weights.v_ref: 5 m/s is outside vehicle A's speed range [1, 1.5] m/s" "1 warning"
# expect: validate 2 strict "weights.v_ref" "--strict refuses it"
name: v_ref_outside_speed_range
description: >
  A reference speed no vehicle can fly: the trade-off it sets between time and fuel is not one
  the team can make.
weights: {w_L: 1, w_T: 1, v_ref: 5}
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
vehicles:
  - {id: A, start: [1, 1], v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 9]}
