# The paper's experiment. Run: cti run experiments/configs/magicc_lab.yaml --out results/magicc_lab
name: magicc_lab
description: >
  The MAGICC Lab experiment of McLain, Beard et al.: three robots cross the 5 m x 5 m field of
  27 known threats to their targets, arriving together, while three pop-up threats are
  detected by robots 2, 1 and 3 in turn and the decoupled planner replans each time. Three
  latency models: none (a new plan is applied at once), this planner's own measured wall time,
  and a fixed 7.5 s, the middle of the paper's Matlab planner's 5 to 10 s. The case figures are
  the analogs of the paper's Figures 7 to 10 (map: planned waypoint paths thin, flown paths
  bold, stretches flown during planning latency dashed) and 11 (range to target).
scenario: ../scenarios/magicc_lab.yaml
mode: simulate
formulations: [decoupled]
sweep:
  simulation.latency: [none, measured, 7.5]
seeds: 1
metrics: [tot_spread_s, tot_error_max_s, arrival_max_s, planned_tot_s, final_planned_tot_s, hits,
          exposure, min_threat_distance, replans, planner_ms_initial, planner_ms_mean, planner_ms_max,
          latency_s_mean, communication_bytes]
tables: [groups, vehicles]
vehicle_metrics: [arrival_time_s, planned_tot_s, tot_error_s, exposure, min_threat_distance, hits, flown_length]
case_figures: {kinds: [map, range]}
