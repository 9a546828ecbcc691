# Fig. 5a on the lab arm with the paper's nominal model (compare fig5a_lab.yaml).
name: fig5a_lab_nominal
description: "Fig. 5a on the lab arm, controller model = the paper.s arm"
robot:
  links:
    - {mass: 2.0, length: 0.3}
    - {mass: 1.2, length: 0.3}
  joints:
    - {type: active, rotor_inertia: 0.25, viscous: 2.6}
    - {type: passive}
controller:
  type: operational
  controlled: [y]
  pole: 10
  model: {preset: paper_arm}
reference:
  - {type: step, initial: start, final: 0.05, time: 0.0}
initial:
  tip: [0.4, 0.0]
  elbow: positive
sensors:
  encoder_counts: [400000, 10000]
  velocity: filtered_difference
  velocity_cutoff: 20
duration: 3.0
