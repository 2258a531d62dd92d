# The replay stress mission. Run: cti run experiments/configs/replay_large.yaml --out OUT
# (scripts/replay_frame_rate.py runs it and measures its replay in headless chromium).
name: replay_large
description: >
  A mission as large as a replay has to play smoothly: 100 vehicles cross a 40 km x 40 km field
  of 2,000 known threats and 20 pop-ups in about an hour, flown closed loop at 10 Hz, so that
  its replay (cases/all/replay.html) holds 3.6 million samples. The turn radius is 60 to 75 m,
  the threat spacing about 900 m.
generator: {field: [40000, 40000], threats: 2000, popups: 20, vehicles: 100, speed: [12.0, 15.0],
            speed_spread: 0.05, psi_dot_max: 0.2, lethal_radius: 120, sensor_range: 800, crossing: straight, k: 4}
mode: simulate
set:
  simulation.control_rate_hz: 10
  vehicles[*].capture_radius: 30
formulations: [decoupled]
seeds: 1
metrics: [tot_spread_s, all_arrived, hits, replans, replan_failures, planner_ms_initial, planner_ms_mean, arrival_max_s]
case_figures: {kinds: [map]}
