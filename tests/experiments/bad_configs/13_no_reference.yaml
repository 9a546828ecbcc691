# expect: reference
name: bad
robot:
  preset: paper_arm
controller:
  controlled: [y]
  pole: 10
initial:
  tip: [0.4, 0.0]
duration: 0.1
