# expect: reference[0].points[2]
name: bad
robot:
  preset: paper_arm
controller:
  controlled: [y]
  pole: 10
reference:
  - type: piecewise_linear
    points: [[0, 0], [0.5, 0.1], [0.4, 0.0]] #<<
initial:
  tip: [0.4, 0.0]
duration: 0.1
