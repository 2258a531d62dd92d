# Run: cti run experiments/configs/centralized_vs_decoupled.yaml --out results/centralized_vs_decoupled
name: centralized_vs_decoupled
description: >
  The decoupled method (each vehicle sends only its coordination function; the team TOT is
  found from them) against a centralized planner that searches the combinations of the
  vehicles' candidate pieces with one Ipopt solve per combination (centralized-enum), run two
  ways: enum-exhaustive solves every combination whose TOT intervals meet (an interval check
  skips the rest, in both ways), enum-bnb also prunes subtrees by exact lower bounds of their
  cost. Random missions with 2 to 8 vehicles and k = 2, 3, 5 or 10 candidate paths each, five
  seeds per size. Both searches span the same combinations, the product of the vehicles'
  piece counts (loiter-loop pieces make a vehicle's count exceed k): `combinations` is that
  k^N-like number, `combinations_evaluated` the Ipopt solves, `search_nodes` the search-tree
  nodes entered, `search_ms` the team-level step alone (decoupled: its TOT solve) without the
  graph, path and piece stages every method shares. The exhaustive search is limited to 5000
  combinations: cases beyond are not run, and the table says how many combinations they would
  have needed; the bounded search is limited only at 10^12. centralized-trajectory (one joint
  NLP over all waypoints, speeds and the TOT, started from the decoupled plan; not a
  combination search) runs for 2 to 4 vehicles only. Over the same pieces both searches must
  find the decoupled optimum (the decomposition is exact): the cost difference measures
  agreement. One case runs at a time (max_jobs): Ipopt solves one problem at a time in the
  process, so cases run side by side would wait for each other and count the wait as plan
  time.
generator: {field: [100, 100], threats: 30, vehicles: 3, speed: [1.0, 1.3], speed_spread: 0.1,
            psi_dot_max: 1.0, lethal_radius: 2.0}
mode: plan
formulations:
  - decoupled
  - {name: centralized-enum, label: enum-exhaustive, set: {branch_and_bound: false, max_combinations: 5000}}
  - {name: centralized-enum, label: enum-bnb, set: {branch_and_bound: true, max_combinations: 1000000000000}}
  - centralized-trajectory
sweep:
  generator.vehicles: [2, 3, 4, 5, 6, 7, 8]
  planner.k: [2, 3, 5, 10]
exclude:
  - {formulation: centralized-trajectory, generator.vehicles: [5, 6, 7, 8]}
seeds: 5
max_jobs: 1
metrics: [team_cost, plan_ms, search_ms, combinations, combinations_evaluated, search_nodes, communication_bytes]
versus: {baseline: decoupled, ratio: [plan_ms, search_ms, communication_bytes], relative_difference: [team_cost, tot_s]}
figures:
  - {name: plan_time, title: "Plan time against team size (line: method; colour: k)", x: generator.vehicles,
     y: plan_ms, log_y: true}
  - {name: search_time, title: "Team-level step alone against team size", x: generator.vehicles, y: search_ms,
     log_y: true}
  - {name: combinations_evaluated, title: "Combinations solved by Ipopt against team size", x: generator.vehicles,
     y: combinations_evaluated, log_y: true}
  - {name: search_space, title: "Combinations spanned (k^N) against team size", x: generator.vehicles,
     y: combinations, log_y: true}
  - {name: communication, title: "Bytes communicated against team size", x: generator.vehicles,
     y: communication_bytes, log_y: true}
