# expect: plan 0
# expect: simulate 0 hits=0
name: huge_heading
description: "heading_deg 1e300, a finite angle: wrapped on reading (the planner's own check refused the plan, exit 3)."
field: {x_min: 0, y_min: 0, x_max: 104.92876481727214, y_max: 76.83256012734935}
weights: {w_L: 1, w_T: 34503.53647474184}
planner: {k: 6, m: 1, exposure: three_point, allow_extension: true, allow_lethal_crossing: false, boundary_edges: true}
simulation: {control_rate_hz: 6.27214, seed: 243, latency: none}
threats:
vehicles:
  - {id: "A", start: [88.03841244514543, 49.71115898961885], v_min: 0.622945522400946, v_max: 0.8098291791212299, psi_dot_max_deg: 17.968348056526704, target: [53.74243594329512, 45.36556407305379], heading_deg: 1e300}
