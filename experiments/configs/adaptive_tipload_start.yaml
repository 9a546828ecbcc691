# Adaptive control (issue 7, experiment a): the 0.5 kg tip load of the paper's robustness test
# is on the arm from the start, the controller starts from the nominal model (no load), and
# recursive least squares adapts the load and the inertial and friction entries of eq. 14's
# model from the filtered momentum rows. y follows a smooth oscillation (persistent excitation)
# between 0 and 5 cm at 0.5 Hz.
name: adaptive_tipload_start
description: "0.5 kg tip load from the start, nominal model, RLS adapts mt, m2, JM1, D1"
robot:
  preset: paper_arm
plant:
  tip_mass: 0.5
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
duration: 10.0
