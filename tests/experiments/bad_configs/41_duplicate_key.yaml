# expect: expected each key once
name: bad
robot:
  preset: paper_arm
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
duration: 0.2 #<<
