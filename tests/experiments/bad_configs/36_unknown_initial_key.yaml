# expect: initial.qdd
name: bad
robot:
  preset: paper_arm
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
  qdd: [0.0, 0.0] #<<
duration: 0.1
