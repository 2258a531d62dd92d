# expect: validate 0 ":14:" "vehicles[0].heading: 90 rad is more than a full turn" "heading_deg" ":17:" "vehicles[0].psi_dot_max: 15 rad/s" "psi_dot_max_deg" "2 warnings"
# expect: validate 2 strict ":14:" "(a warning; --strict refuses it)" !"psi_dot_max"
# expect: plan 2 strict "vehicles[0].heading" "--strict refuses it"
name: degrees_in_radian_keys
description: >
  A heading of 90 and a turn rate of 15 written in the radian keys: both valid (90 rad is a
  heading, 15 rad/s a turn radius of 0.1 m), both almost surely meant in degrees.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
vehicles:
  - id: A
    start: [1, 1]
    heading: 90
    v_min: 1.0
    v_max: 1.5
    psi_dot_max: 15
    target: [19, 9]
