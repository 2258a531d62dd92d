name: magicc_full_scale
description: >
  The paper's full-scale twin of magicc_lab: the same layout in its 63 km x 63 km battle
  area, UAVs at 121-147 m/s (the lab's 0.0096-0.0117 m/s times 12,600) with the same
  10 deg/s heading rate, so every time (TOT, detections, latency) equals the lab's.
  Exposure scales as length / distance^4 = k^-3, so w_T is the lab's times k^3 and w_L the
  lab's divided by k: costs, and therefore every decision, match the lab run.
  Generated from magicc_lab.yaml by scripts/make_scenarios.py.
field: {x_min: 0, y_min: 0, x_max: 63000, y_max: 63000}
weights: {w_L: 7.936507937e-05, w_T: 2.000376e+10, w_F: 0.0}
planner: {k: 10, m: 3, exposure: three_point, allow_extension: true}
simulation: {control_rate_hz: 10, latency: none, seed: 1}
threats:
  - {id: T1, position: [15120, 16380], lethal_radius: 1260}
  - {id: T2, position: [26460, 12600], lethal_radius: 1260}
  - {id: T3, position: [37800, 20160], lethal_radius: 1260}
  - {id: T4, position: [21420, 27720], lethal_radius: 1260}
  - {id: T5, position: [32760, 31500], lethal_radius: 1260}
  - {id: T6, position: [45360, 28980], lethal_radius: 1260}
  - {id: T7, position: [12600, 37800], lethal_radius: 1260}
  - {id: T8, position: [25200, 41580], lethal_radius: 1260}
  - {id: T9, position: [39060, 44100], lethal_radius: 1260}
  - {id: T10, position: [51660, 40320], lethal_radius: 1260}
  - {id: T11, position: [20160, 51660], lethal_radius: 1260}
  - {id: T12, position: [46620, 54180], lethal_radius: 1260}
  - {id: T13, position: [54180, 15120], lethal_radius: 1260}
  - {id: T14, position: [7560, 25200], lethal_radius: 1260}
  - {id: P1, position: [44730, 13230], lethal_radius: 1260, popup: {detect: sensor}}
  - {id: P2, position: [29610, 37170], lethal_radius: 1260, popup: {detect: sensor}}
  - {id: P3, position: [32760, 51030], lethal_radius: 1260, popup: {detect: sensor}}
vehicles:
  - {id: "1", start: [5040, 5040], heading_deg: 45, v_min: 120.96, v_max: 147.42, psi_dot_max_deg: 10, sensor_range: 5670, target: [42840, 49770], capture_radius: 630}
  - {id: "2", start: [32760, 4410], heading_deg: 90, v_min: 120.96, v_max: 147.42, psi_dot_max_deg: 10, sensor_range: 5670, target: [57960, 34020], capture_radius: 630}
  - {id: "3", start: [4410, 32760], heading_deg: 0, v_min: 120.96, v_max: 147.42, psi_dot_max_deg: 10, sensor_range: 5670, target: [36540, 59220], capture_radius: 630}
