name: magicc_full_scale
description: >
  The paper's full-scale twin of magicc_lab: the same layout in its 63 km x 63 km battle
  area, UAVs at 121-147 m/s (the lab's 0.0096-0.0117 m/s times 12,600) with the same
  10 deg/s heading rate, so every time (TOT, detections, latency) equals the lab's.
  Exposure scales as length / distance^4 = k^-3 and length as k, so the lab's weights with
  length_scale k (w_T times k^3, w_L divided by k) make costs, and therefore every
  decision, match the lab run.
  Generated from magicc_lab.yaml by scripts/make_scenarios.py.
field: {x_min: 0, y_min: 0, x_max: 63000, y_max: 63000}
weights: {w_L: 1, w_T: 0.05, w_F: 0.0, length_scale: 12600}
planner: {k: 10, m: 3, exposure: three_point, allow_extension: true, boundary_edges: false}
simulation: {control_rate_hz: 10, latency: none, seed: 1}
threats:
  - {id: T1, position: [11214, 4662], lethal_radius: 1260}
  - {id: T2, position: [10206, 16254], lethal_radius: 1260}
  - {id: T3, position: [9828, 25200], lethal_radius: 1260}
  - {id: T4, position: [11466, 45738], lethal_radius: 1260}
  - {id: T5, position: [9954, 55062], lethal_radius: 1260}
  - {id: T6, position: [22050, 9954], lethal_radius: 1260}
  - {id: T7, position: [22050, 19152], lethal_radius: 1260}
  - {id: T8, position: [20664, 29106], lethal_radius: 1260}
  - {id: T9, position: [21420, 41580], lethal_radius: 1260}
  - {id: T10, position: [21672, 51282], lethal_radius: 1260}
  - {id: T11, position: [30240, 4410], lethal_radius: 1260}
  - {id: T12, position: [32004, 15750], lethal_radius: 1260}
  - {id: T13, position: [31248, 23940], lethal_radius: 1260}
  - {id: T14, position: [30744, 34398], lethal_radius: 1260}
  - {id: T15, position: [30870, 46242], lethal_radius: 1260}
  - {id: T16, position: [30618, 56574], lethal_radius: 1260}
  - {id: T17, position: [42714, 8694], lethal_radius: 1260}
  - {id: T18, position: [41202, 20160], lethal_radius: 1260}
  - {id: T19, position: [40194, 29988], lethal_radius: 1260}
  - {id: T20, position: [42840, 39186], lethal_radius: 1260}
  - {id: T21, position: [41832, 49266], lethal_radius: 1260}
  - {id: T22, position: [50778, 3528], lethal_radius: 1260}
  - {id: T23, position: [50148, 23940], lethal_radius: 1260}
  - {id: T24, position: [51660, 36540], lethal_radius: 1260}
  - {id: T25, position: [51408, 45108], lethal_radius: 1260}
  - {id: T26, position: [60354, 30366], lethal_radius: 1260}
  - {id: T27, position: [60984, 51912], lethal_radius: 1260}
  - {id: P1, position: [18900, 34272], lethal_radius: 1260, popup: {detect: sensor}}
  - {id: P2, position: [30870, 41958], lethal_radius: 1260, popup: {detect: sensor}}
  - {id: P3, position: [41580, 13230], lethal_radius: 1260, popup: {detect: sensor}}
vehicles:
  - {id: "1", start: [7560, 49140], heading_deg: 0, v_min: 120.96, v_max: 147.42, psi_dot_max_deg: 10, sensor_range: 5670, target: [50400, 51660], capture_radius: 630}
  - {id: "2", start: [10080, 31500], heading_deg: 0, v_min: 120.96, v_max: 147.42, psi_dot_max_deg: 10, sensor_range: 5670, target: [37800, 34020], capture_radius: 630}
  - {id: "3", start: [7560, 12600], heading_deg: 0, v_min: 120.96, v_max: 147.42, psi_dot_max_deg: 10, sensor_range: 5670, target: [50400, 12600], capture_radius: 630}
