, expect: got 'this'
name: bad
robot:
  model_file: models/not_a_model.txt
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
