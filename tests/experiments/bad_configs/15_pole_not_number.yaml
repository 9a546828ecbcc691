# expect: expected a number
name: bad
robot:
  preset: paper_arm
controller:
  controlled: [y]
  pole: fast #<<
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
