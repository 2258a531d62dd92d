# expect: simulate 2 "simulation.control_rate_hz" "shorter than one control period"
name: tiny_control_rate
description: >
  A control rate of 1e-300 Hz: one step would outlast the mission.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
  - {id: T2, position: [6, 3], lethal_radius: 0.5}
  - {id: T3, position: [14, 7], lethal_radius: 0.5}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 9]}
  - {id: B, start: [1, 9], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 1]}
simulation: {control_rate_hz: 1e-300}
