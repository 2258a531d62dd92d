# expect: plan 3 "Near" "no loiter loop or detour fits" "none of a length that meets the others, for Near (" !"Far (0 loiter" !"set planner.allow_extension"
name: no_common_tot_loops_do_not_fit
description: >
  Extension is on, but Near's loiter loops (radius 11 m) do not fit in the 12 m field; the message must not suggest turning extension on.
field: {x_min: 0, y_min: 0, x_max: 40, y_max: 12}
planner: {allow_extension: true}
vehicles:
  - {id: Near, start: [1, 6], heading_deg: 0, v_min: 1.0, v_max: 1.05, psi_dot_max_deg: 5.5, target: [5, 6]}
  - {id: Far, start: [1, 11], heading_deg: -5, v_min: 1.0, v_max: 1.05, psi_dot_max_deg: 5.5, target: [39, 8]}
