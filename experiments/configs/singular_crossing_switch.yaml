# Singularity-aware operational control (issue: control that survives singularities). y is
# taken 20 cm down and held; the compensating x keeps drifting and carries the arm onto the
# y-controlled singular curve (det M2H1 = 0) at about 2.2 s. Policy "switch":
#   stop   - the fixed choice: the law refuses (status "dynamic singularity"), the file is written;
#   switch - the paper's suggestion: control x instead until y is controllable again, bumpless;
#   brake  - engage the brake and hold the arm.
name: singular_crossing_switch
description: "y held 20 cm down drifts onto the y-singular curve; policy switch"
robot:
  preset: paper_arm
controller:
  type: operational
  controlled: [y]
  pole: 10
  singularity_threshold: 0.02   # refuse before the torque grows like 1/measure (16 N m here)
  singularity_policy: switch
  act_threshold: 0.05
  return_threshold: 0.15
  replan_time: 0.5
reference:
  - {type: polynomial, start: start, goal: -0.2, time: 0.0, end_time: 2.0}
initial:
  tip: [0.4, 0.0]
  elbow: positive
duration: 4.0
