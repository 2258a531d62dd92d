name: two_threats
description: >
  Degenerate case: two threats. The Voronoi diagram is one bisector line with no vertices;
  clipped to the field it becomes a single edge between two boundary points.
field: {x_min: 0, y_min: 0, x_max: 10, y_max: 10}
threats:
  - {id: T1, position: [4, 5], lethal_radius: 0.5}
  - {id: T2, position: [6, 5], lethal_radius: 0.5}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 45, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [9, 9]}
