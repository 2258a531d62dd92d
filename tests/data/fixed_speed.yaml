# expect: plan 0 formulation=centralized-trajectory
# expect: plan 0
name: fixed_speed
description: "v_min == v_max and no threats: every speed is fixed, and Ipopt stopped before its first iterate (exit 1 from an unchecked empty result)."
field: {x_min: 0, y_min: 0, x_max: 87.19235022418178, y_max: 109.42414134483047}
weights: {w_L: 1, w_T: 359.511226102917}
planner: {k: 7, m: 3, exposure: three_point, allow_extension: true, allow_lethal_crossing: false, boundary_edges: true, tail_tolerance: 0}
simulation: {control_rate_hz: 62.0651, seed: 427, latency: none}
threats: []
vehicles:
  - {id: "uav-1", start: [2.6157705067254535, 32.16135314592052], heading_deg: 13.649841090189454, v_min: 0.9093970096194102, v_max: 0.9093970096194102, psi_dot_max: 3.103253280289115, target: [84.57657971745633, 67.08372457193565]}
