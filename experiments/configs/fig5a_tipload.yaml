# Robustness (paper §5.4): the Fig. 5a step with 0.5 kg at the tip of the plant only.
name: fig5a_tipload
description: "Step response, y controlled (Fig. 5a), 0.5 kg at the tip, nominal model"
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
plant:
  tip_mass: 0.5                # the paper's weight; the controller keeps the nominal model
sample_time: 0.002
duration: 3.0
seed: 1
