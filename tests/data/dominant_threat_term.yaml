# expect: validate 0 "weights.w_T: the threat term is at least" "times the length term on every path inside the field" "weights.length_scale" "1 warning"
# expect: plan 2 strict "weights.w_T" "--strict refuses it"
name: dominant_threat_term
description: >
  Weights for a 63 km field (w_T = 0.05 x 12600^3, lengths in metres) used in the 5 m
  laboratory: on any path inside the field the threat term is above 1e7 times the length
  term, so w_L could not change any plan.
weights: {w_L: 1, w_T: 1.0e11}
field: {x_min: 0, y_min: 0, x_max: 5, y_max: 5}
threats:
  - {id: T1, position: [2.5, 2.5], lethal_radius: 0.2}
  - {id: T2, position: [1.5, 3.5], lethal_radius: 0.2}
vehicles:
  - {id: A, start: [0.5, 0.5], v_min: 0.2, v_max: 0.4, psi_dot_max: 1.0, target: [4.5, 4.5]}
