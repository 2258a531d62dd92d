# Run: cti run experiments/configs/network.yaml --out results/network
name: network
description: >
  Decentralized agreement on the team's TOT over an imperfect network. The decoupled method
  with its three agreement protocols (leader: the functions are gathered at the first vehicle
  hop by hop and theta* is sent back; flooding: every vehicle relays every function until it
  holds all and solves itself; consensus: no function is sent, neighbours average their
  estimates of the team's cost terms at the candidate times), against the ideal exchange
  (every vehicle hears every function at once), which gives the perfect-network optimum. The
  network loses each message at each receiver with probability 0, 10, 30 or 50 %, delays it by
  10 to 50 ms (uniform) after its last byte, and carries 250 kB/s per vehicle; its topology is
  all-to-all, or links only vehicles within 2.5 km of each other at their starts (the starts
  lie along the west edge of a 10 km field, so a 3-vehicle team is often split, a 30-vehicle
  one rarely). Teams of 3, 10 and 30 UAVs (20-26 m/s, 20 deg/s) through 300 threats, k = 6,
  ten Monte Carlo seeds, each drawing its own mission and its own losses. A vehicle that has not
  agreed after 500 rounds plans with what it knows. cost gap: team cost against the ideal
  exchange's on the same mission (versus); disagreement_s: max - min of the adopted TOTs;
  tot_spread_s: of the planned arrivals.
generator: {field: [10000, 10000], threats: 300, vehicles: 3, speed: [20, 26], psi_dot_max_deg: 20,
            lethal_radius: 10, k: 6}
mode: plan
set:
  vehicles[*].capture_radius: 20
  network.delay_s: 0.01
  network.delay_max_s: 0.05
  network.bandwidth_bytes_per_s: 250000
  network.range: 2500
formulations:
  - {name: decoupled, label: ideal}
  - {name: decoupled, label: leader, set: {protocol: leader, max_rounds: 500}}
  - {name: decoupled, label: flooding, set: {protocol: flooding, max_rounds: 500}}
  - {name: decoupled, label: consensus, set: {protocol: consensus, max_rounds: 500}}
sweep:
  network.topology: [all-to-all, range]
  network.loss: [0, 0.1, 0.3, 0.5]
  generator.vehicles: [3, 10, 30]
seeds: 10
group_by: [formulation, network.topology, network.loss, generator.vehicles]
metrics: [team_cost, disagreement_s, tot_spread_s, unagreed_vehicles, agreement_rounds, agreement_s,
          communication_bytes, network_messages, network_loss_share, network_components, plan_ms]
versus: {baseline: ideal, ratio: [communication_bytes], relative_difference: [team_cost]}
figures:
  - {name: disagreement_loss, title: "Disagreement against loss (line: protocol; colour: team size)",
     x: network.loss, y: disagreement_s}
  - {name: bytes_loss, title: "Bytes to agree against loss", x: network.loss, y: communication_bytes, log_y: true}
  - {name: time_loss, title: "Network time to agree against loss", x: network.loss, y: agreement_s, log_y: true}
  - {name: rounds_team, title: "Rounds to agree against team size", x: generator.vehicles, y: agreement_rounds,
     log_x: true, log_y: true}
