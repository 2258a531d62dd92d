# Run: cti run experiments/configs/large_mission.yaml --out results/large_mission
name: large_mission
description: >
  A large mission flown closed loop: 50 vehicles crossing a 100 m x 100 m field among 2,000
  known threats and 20 pop-ups that each vehicle detects with its own sensor, replanning the
  whole team at every detection (decoupled, k = 10). The capture radius is 0.3 m (the default,
  1 % of the field's diagonal, would be 1.4 m, more than half the threat spacing). How long each replan takes at this size,
  whether the team still arrives together, and whether any vehicle is hit. Two seeds.
generator: {field: [100, 100], threats: 2000, popups: 20, vehicles: 50, speed: [1.0, 1.3], speed_spread: 0.1,
            psi_dot_max: 2.0, lethal_radius: 0.3, sensor_range: 3.0, k: 10}
mode: simulate
set:
  vehicles[*].capture_radius: 0.3
formulations: [decoupled]
seeds: 2
metrics: [tot_spread_s, tot_error_max_s, all_arrived, hits, vehicles_hit, min_threat_distance, replans, replan_failures,
          planner_ms_initial, planner_ms_mean, planner_ms_max, communication_bytes]
