# Adaptive control (issue 7, experiment b): the 0.5 kg tip load is attached at t = 4 s while y
# oscillates; the controller starts from the exact (unloaded) model and recursive least
# squares with forgetting (memory about 1 s) tracks the load.
name: adaptive_tipload_midrun
description: "0.5 kg tip load attached at 4 s, RLS adapts mt"
robot:
  preset: paper_arm
controller:
  type: operational
  controlled: [y]
  pole: 10
  adaptation:
    estimator: rls
    parameters: [mt]
reference:
  - {type: sinusoid, amplitude: 0.05, frequency: 0.5}
initial:
  tip: [0.4, 0.0]
  elbow: positive
events:
  - {time: 4.0, type: attach_payload, mass: 0.5}
duration: 10.0
