name: collinear_threats
description: >
  Degenerate case: threats on one line. The Delaunay triangulation has no faces, so the
  Voronoi diagram is a set of parallel bisector lines, clipped to the field.
field: {x_min: 0, y_min: 0, x_max: 10, y_max: 10}
threats:
  - {id: T1, position: [2, 5], lethal_radius: 0.4}
  - {id: T2, position: [4, 5], lethal_radius: 0.4}
  - {id: T3, position: [6, 5], lethal_radius: 0.4}
  - {id: T4, position: [8, 5], lethal_radius: 0.4}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 90, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [9, 9]}
  - {id: B, start: [9, 1], heading_deg: 90, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [1, 9]}
