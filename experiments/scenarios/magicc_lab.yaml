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
weights: {w_L: 1.0, w_T: 0.01, w_F: 0.0}

planner: {k: 10, m: 3, exposure: three_point, allow_extension: true}

simulation: {control_rate_hz: 10, latency: none, seed: 1}

threats:
  - {id: T1,  position: [1.20, 1.30], lethal_radius: 0.10}
  - {id: T2,  position: [2.10, 1.00], lethal_radius: 0.10}
  - {id: T3,  position: [3.00, 1.60], lethal_radius: 0.10}
  - {id: T4,  position: [1.70, 2.20], lethal_radius: 0.10}
  - {id: T5,  position: [2.60, 2.50], lethal_radius: 0.10}
  - {id: T6,  position: [3.60, 2.30], lethal_radius: 0.10}
  - {id: T7,  position: [1.00, 3.00], lethal_radius: 0.10}
  - {id: T8,  position: [2.00, 3.30], lethal_radius: 0.10}
  - {id: T9,  position: [3.10, 3.50], lethal_radius: 0.10}
  - {id: T10, position: [4.10, 3.20], lethal_radius: 0.10}
  - {id: T11, position: [1.60, 4.10], lethal_radius: 0.10}
  - {id: T12, position: [3.70, 4.30], lethal_radius: 0.10}
  - {id: T13, position: [4.30, 1.20], lethal_radius: 0.10}
  - {id: T14, position: [0.60, 2.00], lethal_radius: 0.10}
  # Pop-up threats: unknown at the start, detected within a robot's sensor range.
  - {id: P1, position: [3.55, 1.05], lethal_radius: 0.10, popup: {detect: sensor}}
  - {id: P2, position: [2.35, 2.95], lethal_radius: 0.10, popup: {detect: sensor}}
  - {id: P3, position: [2.60, 4.05], lethal_radius: 0.10, popup: {detect: sensor}}

vehicles:
  - id: "1"
    start: [0.40, 0.40]
    heading_deg: 45
    v_min: 0.0096
    v_max: 0.0117
    psi_dot_max_deg: 10
    sensor_range: 0.45
    target: [3.40, 3.95]
    capture_radius: 0.05
  - id: "2"
    start: [2.60, 0.35]
    heading_deg: 90
    v_min: 0.0096
    v_max: 0.0117
    psi_dot_max_deg: 10
    sensor_range: 0.45
    target: [4.60, 2.70]
    capture_radius: 0.05
  - id: "3"
    start: [0.35, 2.60]
    heading_deg: 0
    v_min: 0.0096
    v_max: 0.0117
    psi_dot_max_deg: 10
    sensor_range: 0.45
    target: [2.90, 4.70]
    capture_radius: 0.05
