# expect: validate 0 "weights.w_T: the threat term is at most" "of the length term on every vehicle's straight line" "weights.length_scale" "1 warning"
# expect: plan 2 strict "weights.w_T" "--strict refuses it"
name: negligible_threat_term
description: >
  The laboratory's weights (w_L 1, w_T 0.05) in a 20 km field: exposure, a length^-3, is
  about 1e-11 of the length term, so the threats could not change any plan.
weights: {w_L: 1, w_T: 0.05}
field: {x_min: 0, y_min: 0, x_max: 20000, y_max: 10000}
threats:
  - {id: T1, position: [10000, 5000], lethal_radius: 1000}
  - {id: T2, position: [6000, 3000], lethal_radius: 500}
vehicles:
  - {id: A, start: [1000, 1000], v_min: 100, v_max: 150, psi_dot_max_deg: 10, target: [19000, 9000]}
