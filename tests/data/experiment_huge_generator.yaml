# expect: run 2 "generator.threats" "at most 1e+06"
name: experiment_huge_generator
description: A generator asked for 10^9 threats; validation ran out of memory.
mode: plan
formulations: [decoupled]
generator: {field: [100, 100], threats: 1000000000, vehicles: 3}
