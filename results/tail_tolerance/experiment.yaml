# Run: cti run experiments/configs/tail_tolerance.yaml --out results/tail_tolerance
name: tail_tolerance
description: >
  What planner.tail_tolerance buys and costs: exposure sums leave out far threats once a
  certified bound on them is below this share of the sum (0: every threat is summed). Random
  missions as in scaling.yaml (one threat per 0.1 km^2, 3 vehicles, k = 10) at 10,000 and
  100,000 threats, one case at a time. The sums only ever leave exposure out, never add it,
  so a team cost can only fall with the tolerance, by at most its share (same seed: same
  mission in every row of a threat count).
generator: {field: [31623, 31623], threats: 10000, vehicles: 3, speed: [20, 26], crossing: straight,
            psi_dot_max_deg: 20, lethal_radius: 10, k: 10}
mode: plan
set:
  vehicles[*].capture_radius: 20
formulations: [decoupled]
sweep:
  "generator.threats, generator.field":
    - [10000, [31623, 31623]]
    - [100000, [100000, 100000]]
  planner.tail_tolerance: [0, 1e-6, 1e-4, 1e-3, 1e-2]
seeds: 1
max_jobs: 1
group_by: [generator.threats, planner.tail_tolerance]
metrics: [plan_ms, graph_ms, coordination_ms, check_ms, peak_mb, team_cost, tot_s]
