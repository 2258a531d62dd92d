# expect: validate 2 "planner.candidate_overlap" "must be in (0, 1]"
name: candidate_overlap_zero
description: >
  Candidates may share no part of their length: every two paths from one start share their
  first edge, so the rule could never take a second. A share of 0 is refused.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
planner: {candidate_overlap: 0}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 9]}
