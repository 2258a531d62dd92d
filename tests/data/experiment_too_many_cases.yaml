# expect: run 2 "sweep" "5000000 cases" "100000"
name: experiment_too_many_cases
description: 50 values x 100000 seeds = 5 million cases, which validated for minutes with no output.
mode: plan
formulations: [decoupled]
generator: {field: [100, 100], threats: 20, vehicles: 3}
sweep:
  planner.k: [5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54]
seeds: 100000
