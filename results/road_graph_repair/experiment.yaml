# Run: cti run experiments/configs/road_graph_repair.yaml --out results/road_graph_repair
name: road_graph_repair
description: >
  The road graph with and without repairs (planner.repair_edges), on random missions whose
  threats have unequal lethal radii (each the base radius times U[1 - s, 1 + s], s the
  lethal_radius_spread) and, for comparison, equal ones (s = 0, where both graphs are the
  same). A plain Voronoi edge between two threats of unequal lethal radii runs into the larger
  disc and is dropped; repaired, it is replaced by detours around that disc, so that a route
  between the discs stays in the graph. 30 threats in a 100 m field (mean spacing 18.3 m),
  turn radius 0.3 and 0.1 times the spacing, base lethal radius 0.16 and 0.25 times it,
  a wide (1.0-1.3 m/s) and a tight (1.0-1.02 m/s) speed range, extension on and off, the
  default planner otherwise (field constraint, fallback search). Refusals by reason in refusals.md (scripts/refusal_reasons.py).
generator: {field: [100, 100], threats: 30, vehicles: 3, speed: [1.0, 1.3], psi_dot_max: 0.24,
            lethal_radius: 5.5, k: 10}
mode: plan
formulations: [decoupled]
sweep:
  planner.repair_edges: [true, false]
  generator.lethal_radius_spread: [0.0, 0.6]
  # R / spacing 0.3 and 0.1 at v_max = 1.3 m/s
  generator.psi_dot_max: [0.237, 0.71]
  generator.lethal_radius: [3.0, 4.57]
  generator.speed: [[1.0, 1.3], [1.0, 1.02]]
  planner.allow_extension: [true, false]
seeds: 10
group_by: [planner.repair_edges, generator.lethal_radius_spread, planner.allow_extension]
metrics: [team_cost, plan_ms, graph_ms, paths_ms, coordination_ms, extended_vehicles]
