# expect: validate 2 ":8:" "aliases (*name) are not allowed"
name: alias_bomb
description: >
  Ten levels of nine aliases of the level before: a 1 kB file whose tree, walked naively,
  has 9^10 leaves. The first alias is refused before any tree is built.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
a0: &a0 [x, x, x, x, x, x, x, x, x]
a1: &a1 [*a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0]
a2: &a2 [*a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1]
a3: &a3 [*a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2]
a4: &a4 [*a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3]
a5: &a5 [*a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4]
a6: &a6 [*a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5]
a7: &a7 [*a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6]
a8: &a8 [*a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7]
a9: &a9 [*a8, *a8, *a8, *a8, *a8, *a8, *a8, *a8, *a8]
a10: &a10 [*a9, *a9, *a9, *a9, *a9, *a9, *a9, *a9, *a9]
threats:
  - {id: T1, position: [10, 5], lethal_radius: 1}
vehicles:
  - {id: A, start: [1, 1], v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 9]}
