# expect: plan 3 "vehicles Near" "and Far" "do not overlap" "set planner.allow_extension: true"
name: no_common_tot_without_extension
description: >
  No threats, so each vehicle's only road is its direct segment (3 m and 18 m); without extension no common time exists. The message names the vehicles by id.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 20}
planner: {allow_extension: false}
vehicles:
  - {id: Near, start: [1, 1], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [4, 1]}
  - {id: Far, start: [1, 18], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 18]}
