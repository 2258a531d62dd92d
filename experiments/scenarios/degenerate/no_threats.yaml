name: no_threats
description: >
  Degenerate case: an empty threat field. The Voronoi diagram has no vertices and no edges;
  every vehicle must still get a plan through its direct start-target edge.
field: {x_min: 0, y_min: 0, x_max: 10, y_max: 10}
threats: []
vehicles:
  - {id: A, start: [1, 1], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [9, 8]}
  - {id: B, start: [1, 5], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [9, 6]}
