# Fig. 5b: x controlled (y compensates), step from x = 0.40 m to 0.45 m, perfect sensors.
name: fig5b_ideal
description: "Step response, x controlled (Fig. 5b), ideal sensors"
robot:
  preset: paper_arm
controller:
  type: operational
  controlled: [x]
  pole: 10
reference:
  - type: step
    initial: start
    final: 0.45
    time: 0.0
initial:
  tip: [0.4, 0.0]
  elbow: positive
sample_time: 0.002
duration: 3.0
seed: 1
