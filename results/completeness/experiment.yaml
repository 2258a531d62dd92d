# Run: cti run experiments/configs/completeness.yaml --out results/completeness
name: completeness
description: >
  How often the decoupled planner refuses a random mission, and why, across the hard regimes:
  turn radius R = v_max / psi_dot_max from 0.02 to 1 times the mean threat spacing (18.3 m
  here: 30 threats in a 100 m field), lethal radius 0.1, 0.25 and 0.4 times the spacing (from 0.5 the discs cover most of the field and the generator finds no room for starts and targets), a wide
  (1.0-1.3 m/s) and a tight (1.0-1.02 m/s) speed range, extension on and off; five seeds per
  cell. Two planners on the same missions: `complete` (the defaults: the field is a
  constraint, and a vehicle none of whose road-graph candidates can be flown safely gets a path
  from the curvature-bounded search of the plane) and `graph-only` (planner.fallback_search
  off, planner.allow_leaving_field on: the road-graph candidates alone, allowed to leave the
  field). Both offer every loop count that can still lower the team cost. A failed case is a
  refusal (exit 3); its reason is in runs.jsonl, tallied by scripts/refusal_reasons.py into
  refusals.md.
generator: {field: [100, 100], threats: 30, vehicles: 3, speed: [1.0, 1.3], psi_dot_max: 0.24,
            lethal_radius: 5.5, k: 10}
mode: plan
formulations: [decoupled]
sweep:
  "planner.fallback_search, planner.allow_leaving_field":
    - [true, false]
    - [false, true]
  # R / spacing 0.02, 0.1, 0.3, 1 at v_max = 1.3 m/s (about the same at 1.02 m/s / 1.3)
  generator.psi_dot_max: [3.55, 0.71, 0.237, 0.071]
  generator.lethal_radius: [1.83, 4.57, 7.3]
  generator.speed: [[1.0, 1.3], [1.0, 1.02]]
  planner.allow_extension: [true, false]
seeds: 5
group_by: [planner.fallback_search, generator.psi_dot_max, generator.lethal_radius]
metrics: [team_cost, plan_ms, graph_ms, paths_ms, coordination_ms, trajectory_ms, extended_vehicles]
