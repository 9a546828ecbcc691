# expect: controller.algorithm
name: bad
robot:
  preset: paper_arm
controller:
  type: joint_space
  controlled: [q2]
  algorithm: recursive #<<
reference:
  - {type: step, final: 0.5}
initial:
  q: [0.0, 1.0]
duration: 0.1
