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

planner: {k: 10, m: 3, exposure: three_point, allow_extension: true, boundary_edges: false}

simulation: {control_rate_hz: 10, latency: none, seed: 1}

threats:
  - {id: T1, position: [0.89, 0.37], lethal_radius: 0.10}
  - {id: T2, position: [0.81, 1.29], lethal_radius: 0.10}
  - {id: T3, position: [0.78, 2.00], lethal_radius: 0.10}
  - {id: T4, position: [0.91, 3.63], lethal_radius: 0.10}
  - {id: T5, position: [0.79, 4.37], lethal_radius: 0.10}
  - {id: T6, position: [1.75, 0.79], lethal_radius: 0.10}
  - {id: T7, position: [1.75, 1.52], lethal_radius: 0.10}
  - {id: T8, position: [1.64, 2.31], lethal_radius: 0.10}
  - {id: T9, position: [1.70, 3.30], lethal_radius: 0.10}
  - {id: T10, position: [1.72, 4.07], lethal_radius: 0.10}
  - {id: T11, position: [2.40, 0.35], lethal_radius: 0.10}
  - {id: T12, position: [2.54, 1.25], lethal_radius: 0.10}
  - {id: T13, position: [2.48, 1.90], lethal_radius: 0.10}
  - {id: T14, position: [2.44, 2.73], lethal_radius: 0.10}
  - {id: T15, position: [2.45, 3.67], lethal_radius: 0.10}
  - {id: T16, position: [2.43, 4.49], lethal_radius: 0.10}
  - {id: T17, position: [3.39, 0.69], lethal_radius: 0.10}
  - {id: T18, position: [3.27, 1.60], lethal_radius: 0.10}
  - {id: T19, position: [3.19, 2.38], lethal_radius: 0.10}
  - {id: T20, position: [3.40, 3.11], lethal_radius: 0.10}
  - {id: T21, position: [3.32, 3.91], lethal_radius: 0.10}
  - {id: T22, position: [4.03, 0.28], lethal_radius: 0.10}
  - {id: T23, position: [3.98, 1.90], lethal_radius: 0.10}
  - {id: T24, position: [4.10, 2.90], lethal_radius: 0.10}
  - {id: T25, position: [4.08, 3.58], lethal_radius: 0.10}
  - {id: T26, position: [4.79, 2.41], lethal_radius: 0.10}
  - {id: T27, position: [4.84, 4.12], lethal_radius: 0.10}
  # Pop-up threats: unknown at the start, detected within a robot's sensor range.
  - {id: P1, position: [1.50, 2.72], lethal_radius: 0.10, popup: {detect: sensor}}
  - {id: P2, position: [2.45, 3.33], lethal_radius: 0.10, popup: {detect: sensor}}
  - {id: P3, position: [3.30, 1.05], lethal_radius: 0.10, popup: {detect: sensor}}

vehicles:
  - id: "1"
    start: [0.60, 3.90]
    heading_deg: 0
    v_min: 0.0096
    v_max: 0.0117
    psi_dot_max_deg: 10
    sensor_range: 0.45
    target: [4.00, 4.10]
    capture_radius: 0.05
  - id: "2"
    start: [0.80, 2.50]
    heading_deg: 0
    v_min: 0.0096
    v_max: 0.0117
    psi_dot_max_deg: 10
    sensor_range: 0.45
    target: [3.00, 2.70]
    capture_radius: 0.05
  - id: "3"
    start: [0.60, 1.00]
    heading_deg: 0
    v_min: 0.0096
    v_max: 0.0117
    psi_dot_max_deg: 10
    sensor_range: 0.45
    target: [4.00, 1.00]
    capture_radius: 0.05
