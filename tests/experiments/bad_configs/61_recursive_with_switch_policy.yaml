# expect: controller.algorithm
name: bad
robot:
  preset: paper_arm
controller:
  controlled: [y]
  algorithm: recursive #<<
  singularity_policy: switch
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
