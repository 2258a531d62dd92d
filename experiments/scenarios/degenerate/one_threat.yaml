name: one_threat
description: >
  Degenerate case: a single threat, on vehicle A's straight line. Its Voronoi cell is the
  whole plane, so the diagram has no edges of its own; the field's corners as helper sites
  give a ring of roads around the threat, which A takes instead of flying through it.
field: {x_min: 0, y_min: 0, x_max: 10, y_max: 10}
threats:
  - {id: T1, position: [5, 5], lethal_radius: 0.5}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 45, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [9, 9]}
  - {id: B, start: [1, 9], heading_deg: -45, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [9, 2]}
