# Adaptive control (issue 7, experiment c): the controller's model is wrong by 30% in each
# entry the arm's motion excites (m2 +30%, J_M -30%, D1 +30%; m1 is held, as only
# J_M + m1 L1^2/3 is seen), and recursive least squares adapts m2, J_M and D1.
name: adaptive_param_error
description: "Model 30% off (m2 +30%, JM -30%, D1 +30%), RLS adapts m2, JM1, D1"
robot:
  preset: paper_arm
controller:
  type: operational
  controlled: [y]
  pole: 10
  model:
    links:
      - {mass: 2.0, length: 0.3}
      - {mass: 1.3, length: 0.3}
    joints:
      - {type: active, rotor_inertia: 0.168, viscous: 2.86}
      - {type: passive}
  adaptation:
    estimator: rls
    parameters: [m2, JM1, D1]
reference:
  - {type: sinusoid, amplitude: 0.05, frequency: 0.5}
initial:
  tip: [0.4, 0.0]
  elbow: positive
duration: 10.0
