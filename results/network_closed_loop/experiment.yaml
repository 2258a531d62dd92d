# Run: cti run experiments/configs/network_closed_loop.yaml --out results/network_closed_loop
name: network_closed_loop
description: >
  The agreement protocols in closed loop: the flights of experiments/configs/network.yaml's
  teams through a field with pop-up threats, where each detection triggers a replan whose TOTs
  the vehicles agree over the network before it takes over (the network time is added to the
  planner's); a vehicle that has not agreed within 20 rounds (about 1 s at these delays) keeps
  flying its previous plan. Random missions of 3 and 10 UAVs (20-26 m/s, 20 deg/s) on a 10 km
  field with 300 known threats and 20 pop-ups seen at 500 m, all-to-all links losing 0, 30 or
  50 % of the messages (10-50 ms delay, 250 kB/s), ten seeds. ideal: every function heard at
  once, the baseline. kept_previous_plans counts the vehicles that flew on their previous
  plan, over every replan of a flight.
generator: {field: [10000, 10000], threats: 300, popups: 20, sensor_range: 500, vehicles: 3, speed: [20, 26],
            psi_dot_max_deg: 20, lethal_radius: 10, k: 6}
mode: simulate
set:
  vehicles[*].capture_radius: 20
  network.delay_s: 0.01
  network.delay_max_s: 0.05
  network.bandwidth_bytes_per_s: 250000
formulations:
  - {name: decoupled, label: ideal}
  - {name: decoupled, label: leader, set: {protocol: leader, max_rounds: 20}}
  - {name: decoupled, label: flooding, set: {protocol: flooding, max_rounds: 20}}
  - {name: decoupled, label: consensus, set: {protocol: consensus, max_rounds: 20}}
sweep:
  network.loss: [0, 0.3, 0.5]
  generator.vehicles: [3, 10]
seeds: 10
group_by: [formulation, network.loss, generator.vehicles]
metrics: [tot_spread_s, hits, all_arrived, replans, kept_previous_plans, agreement_s_max, communication_bytes,
          tot_error_max_s]
versus: {baseline: ideal, ratio: [communication_bytes]}
figures:
  - {name: tot_spread_loss, title: "Arrival spread against loss (line: protocol; colour: team size)", x: network.loss,
     y: tot_spread_s}
  - {name: kept_previous_loss, title: "Vehicles that flew on their previous plan against loss", x: network.loss,
     y: kept_previous_plans}
