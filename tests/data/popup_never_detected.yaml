# expect: validate 0 ":13:" "threats[1].popup.detect: no vehicle has a sensor_range" "pop-ups P1, P2" "can never be detected" "1 warning"
# expect: simulate 2 strict "can never be detected" "--strict refuses it"
name: popup_never_detected
description: >
  Two pop-ups detected by sensor, and no vehicle has a sensor_range (it defaults to 0): the
  pop-ups would never appear and the flight would look as if they did not exist.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
  - id: P1
    position: [6, 3]
    lethal_radius: 0.5
    popup: {detect: sensor}
  - {id: P2, position: [14, 7], lethal_radius: 0.5, popup: {detect: sensor}}
vehicles:
  - {id: A, start: [1, 1], v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 9]}
