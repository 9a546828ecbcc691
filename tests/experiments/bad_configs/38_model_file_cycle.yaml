# expect: without a cycle
name: bad
robot:
  model_file: models/cycle_a.yaml
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
