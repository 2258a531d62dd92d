# expect: plan 0
# expect: simulate 0 hits=0
name: threat_on_straight_line
description: >
  One threat on the straight line from A's start to its target: the diagram has no edges, so the only road was the direct one, through the threat.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
vehicles:
  - {id: A, start: [1, 5], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 5]}
