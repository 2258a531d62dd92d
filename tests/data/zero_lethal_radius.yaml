# expect: validate 0 ":10:" "threats[1]: the lethal radius of T2, T3 is not given, so 0" "1 warning"
# expect: validate 2 strict "lethal radius" "--strict refuses it"
name: zero_lethal_radius
description: >
  Two threats without a lethal_radius (it defaults to 0): their exposure counts, but nothing
  can be hit by them, which is seldom what was meant.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
  - {id: T2, position: [6, 3]}
  - {id: T3, position: [14, 7]}
vehicles:
  - {id: A, start: [1, 1], v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 9]}
