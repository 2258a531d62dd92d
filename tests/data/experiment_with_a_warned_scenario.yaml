# expect: run 0 "warning: " "negligible_threat_term.yaml: weights.w_T: the threat term is at most" "1 of 1 cases recorded"
name: experiment_with_a_warned_scenario
description: >
  An experiment over a scenario file whose weights make the threats negligible: the run goes
  ahead, and says so once, before its cases.
scenario: negligible_threat_term.yaml
mode: plan
formulations: [decoupled]
seeds: 1
