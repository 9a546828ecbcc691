# expect: initial.q
name: bad
robot:
  preset: paper_arm
controller:
  controlled: [y]
  pole: 10
reference:
  - {type: step, final: 0.05}
initial:
  q: [0.1, 1.0, 0.3] #<<
duration: 0.1
