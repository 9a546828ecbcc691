# Fig. 5a on the lab arm (session.yaml's true parameters), with the model identified from
# session.csv as the controller's model (eq. 14). Run the walkthrough in data/README.md first:
# it writes out/data/lab_fit.yaml. fig5a_lab_nominal.yaml is the same run with the paper's model.
name: fig5a_lab_fitted
description: "Fig. 5a on the lab arm, controller model identified from the lab's CSV"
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
  model: {model_file: ../../out/data/lab_fit.yaml}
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
