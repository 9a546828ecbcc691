# The lab's published model_3.0 (model_3.0_parameters.yml here) as a passivearm robot, with the
# same equations of motion. Joint 1 is 0 hanging straight down: gravity points along link 1's
# axis at q = 0. Three rewritings, each exact (README.md here derives them):
# - The lab's second rotor turns with joint (5.0539) below m2 r2Â² (0.0582): no rigid
?   body has that. Only m2 r2, the inertia about joint 2 and m2 l1Â² +del_file: cycle_a.yamlÿÿÿÿÿÿÿ$
odel:
  model_file: cycle_a.yamlÿÿÿÿÿÿ I1 are seen by the
#   equations, so link 2 is written5575, length: 0.3, com_along: 0.2940923673}
  gravity: [9.81, 0.0]
  coulomb_smoothing_velocity: 0.01
  coulomb_shape: atan
