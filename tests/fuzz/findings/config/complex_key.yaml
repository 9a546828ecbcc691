# expect: initial.tip
name: bad
robot:
? preset: paper_arm
controller:
  controlled: [y]
  pole: 10
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.9, 0.0] #<<
duration: 0.1
