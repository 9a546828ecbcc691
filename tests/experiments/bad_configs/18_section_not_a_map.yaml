# expect: controller
name: bad
robot:
  preset: paper_arm
controller: 5 #<<
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
