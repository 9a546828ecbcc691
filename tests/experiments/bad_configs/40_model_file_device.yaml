# expect: expected a regular file, got a device
name: bad
robot:
  model_file: /dev/zero #<<
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
