name: walled_target
description: >
  Degenerate case: vehicle A's target is walled in by eight threats whose lethal radii
  overlap, so every road to it crosses a lethal radius. Planning must refuse (exit 3, naming
  vehicle A) unless planner.allow_lethal_crossing lets it through, flagged.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 20}
threats:
  - {id: W1, position: [13.000000, 10.000000], lethal_radius: 1.5}
  - {id: W2, position: [12.121320, 12.121320], lethal_radius: 1.5}
  - {id: W3, position: [10.000000, 13.000000], lethal_radius: 1.5}
  - {id: W4, position: [7.878680, 12.121320], lethal_radius: 1.5}
  - {id: W5, position: [7.000000, 10.000000], lethal_radius: 1.5}
  - {id: W6, position: [7.878680, 7.878680], lethal_radius: 1.5}
  - {id: W7, position: [10.000000, 7.000000], lethal_radius: 1.5}
  - {id: W8, position: [12.121320, 7.878680], lethal_radius: 1.5}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 45, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [10, 10]}
  - {id: B, start: [1, 19], heading_deg: -45, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [19, 2]}
