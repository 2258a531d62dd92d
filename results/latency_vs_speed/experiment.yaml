# Run: cti run experiments/configs/latency_vs_speed.yaml --out results/latency_vs_speed
name: latency_vs_speed
description: >
  The paper's latency finding: "the faster the nominal speed of the robots, the greater the
  degradation due to computational latency"; at three times their speed the lab robots hit
  threats and missed the simultaneous arrival. The MAGICC Lab mission at 1, 3 and 10 times the
  robots' speeds (same heading-rate limit, so turns widen with speed), against four latency
  models: none, this planner's own measured wall time, and fixed 5 s and 10 s delays (the
  paper's Matlab planner took 5 to 10 s). During a latency the robots hold their last
  commands. Ten Monte Carlo seeds of 5 mm position-measurement noise per setting; every
  setting sees the same ten noise seeds.
scenario: ../scenarios/magicc_lab.yaml
mode: simulate
formulations: [decoupled]
set:
  simulation.position_noise_std: 0.005
sweep:
  simulation.speed_scale: [1, 3, 10]
  simulation.latency: [none, measured, 5, 10]
seeds: 10
metrics: [tot_spread_s, tot_error_max_s, hits, vehicles_hit, all_arrived, min_threat_distance, replans, replan_failures,
          planner_ms_mean, latency_s_mean]
figures:
  - {name: tot_spread, title: "TOT spread against latency, per speed scale", x: simulation.latency, y: tot_spread_s}
  - {name: hits, title: "Threat hits against latency, per speed scale", x: simulation.latency, y: hits}
  - {name: min_threat_distance, title: "Closest approach to a threat", x: simulation.latency, y: min_threat_distance}
case_figures: {kinds: [map], where: {simulation.speed_scale: 3}}
