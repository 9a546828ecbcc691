# Fig. 5a of Arai & Tachi (1991): y controlled, step of 5 cm from rest, perfect sensors.
name: fig5a_ideal
description: "Step response, y controlled (Fig. 5a), ideal sensors"
robot:
  preset: paper_arm
controller:
  type: operational
  controlled: [y]
  pole: 10          # triple pole at -10 rad/s (the paper does not give it)
reference:
  - type: step
    initial: start
    final: 0.05
    time: 0.0
initial:
  tip: [0.4, 0.0]
  elbow: positive   # psi > 0
sample_time: 0.002
duration: 3.0
seed: 1
