# Robustness (paper §5.4): the Fig. 5b step with 0.5 kg at the tip of the plant only.
name: fig5b_tipload
description: "Step response, x controlled (Fig. 5b), 0.5 kg at the tip, nominal model"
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
plant:
  tip_mass: 0.5                # the paper's weight; the controller keeps the nominal model
sample_time: 0.002
duration: 3.0
seed: 1
