name: magicc_lab
description: >
  Reconstruction of the BYU MAGICC Lab experiment (McLain, Beard et al., "Experimental
  demonstration of multiple robot cooperative target intercept"): three wheeled robots that
  emulate constant-altitude UAVs cross a 5 m x 5 m field of known threats to reach their
  preassigned targets at the same time. Speeds 0.0096-0.0117 m/s (a 63 km battle area flown
  at 122-149 m/s, scaled), heading rate under 10 deg/s, paths of about 4 m, arrival near
  390 s. The threat layout follows the spirit of the paper's Figure 1: robot 2's target is
  close, so it must take a longer, safe route to arrive with the others. Three pop-up
  threats lie across the robots' routes; robots 2, 1 and 3 detect them in turn with their
  sensors, as in the paper's Figures 7 to 9.

field: {x_min: 0.0, y_min: 0.0, x_max: 5.0, y_max: 5.0}

# Cost J = w_L L + w_T E v_ref / v: exposure dominates, length breaks near-ties.
weights: {w_L: 1.0, w_T: 0.05, w_F: 0.0}

planner: {k: 10, m: 3, exposure: three_point, allow_extension: true}

simulation: {control_rate_hz: 10, latency: none, seed: 1}

threats:
  - {id: T1, position: [0.83, 0.52], lethal_radius: 0.10}
  - {id: T2, position: [0.89, 1.55], lethal_radius: 0.10}
  - {id: T3, position: [1.01, 2.31], lethal_radius: 0.10}
  - {id: T4, position: [0.84, 4.38], lethal_radius: 0.10}
  - {id: T5, position: [2.17, 0.49], lethal_radius: 0.10}
  - {id: T6, position: [2.10, 1.49], lethal_radius: 0.10}
  - {id: T7, position: [2.01, 2.35], lethal_radius: 0.10}
  - {id: T8, position: [2.01, 3.66], lethal_radius: 0.10}
  - {id: T9, position: [1.96, 4.61], lethal_radius: 0.10}
  - {id: T10, position: [3.03, 0.31], lethal_radius: 0.10}
  - {id: T11, position: [3.06, 1.54], lethal_radius: 0.10}
  - {id: T12, position: [2.86, 2.29], lethal_radius: 0.10}
  - {id: T13, position: [3.11, 3.49], lethal_radius: 0.10}
  - {id: T14, position: [3.05, 4.67], lethal_radius: 0.10}
  - {id: T15, position: [4.04, 0.69], lethal_radius: 0.10}
  - {id: T16, position: [3.79, 4.38], lethal_radius: 0.10}
  # Pop-up threats: unknown at the start, detected within a robot's sensor range.
  - {id: P1, position: [3.55, 1.05], lethal_radius: 0.10, popup: {detect: sensor}}
  - {id: P2, position: [2.35, 2.95], lethal_radius: 0.10, popup: {detect: sensor}}
  - {id: P3, position: [2.60, 4.05], lethal_radius: 0.10, popup: {detect: sensor}}

vehicles:
  - id: "1"
    start: [0.50, 3.60]
    heading_deg: -20
    v_min: 0.0096
    v_max: 0.0117
    psi_dot_max_deg: 10
    sensor_range: 0.45
    target: [4.20, 1.40]
    capture_radius: 0.05
  - id: "2"
    start: [0.50, 2.25]
    heading_deg: 0
    v_min: 0.0096
    v_max: 0.0117
    psi_dot_max_deg: 10
    sensor_range: 0.45
    target: [3.60, 2.60]
    capture_radius: 0.05
  - id: "3"
    start: [0.50, 1.00]
    heading_deg: 20
    v_min: 0.0096
    v_max: 0.0117
    psi_dot_max_deg: 10
    sensor_range: 0.45
    target: [4.00, 3.50]
    capture_radius: 0.05
