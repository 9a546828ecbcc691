# expect: reference[0].final
name: bad
robot:
  preset: paper_arm
controller:
  controlled: [y]
  pole: 10
reference:
  - {type: step, time: 0.1} #<<
initial:
  tip: [0.4, 0.0]
duration: 0.1
