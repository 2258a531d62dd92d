# The smallest experiment that draws a publication figure: scripts/check_install.sh and
# scripts/check_wheel.sh run it with an installed cti to check that `cti run` finds its
# figures package (cti.figures) and palette there.
name: tiny
generator: {field: [60, 60], threats: 8, vehicles: 2, speed: [2.0, 2.5], psi_dot_max: 1.0, k: 3, lethal_radius: 1.0}
mode: plan
formulations: [decoupled]
sweep: {planner.k: [2, 3]}
seeds: 2
figures:
  - {name: cost, x: planner.k, y: team_cost}
