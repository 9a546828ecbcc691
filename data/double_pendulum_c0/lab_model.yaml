# The lab's published model_3.0 (model_3.0_parameters.yml here) as a passivearm robot, with the
# same equations of motion. Joint 1 is 0 hanging straight down: gravity points along link 1's
# axis at q = 0. Three rewritings, each exact (README.md here derives them):
# - The lab's second rotor turns with link 1 (M12 gains -gr Ir). In passivearm's terms that is
#   I2 - gr Ir about joint 2 and a rotor inertia (gr² + gr) Ir on joint 2, (gr² + gr + 1) Ir on
#   joint 1.
# - The lab's link 2 has an inertia about its joint (0.0539) below m2 r2² (0.0582): no rigid
#   body has that. Only m2 r2, the inertia about joint 2 and m2 l1² + I1 are seen by the
#   equations, so link 2 is written as the lightest body with the same first moment and inertia
#   (a point mass: 0.616 kg at 0.294 m), and link 1's first moment and inertia take up the
#   difference in m2 l1 and m2 l1².
# - Friction cf atan(100 q̇) is C (2/π) atan(q̇ / v_s) with C = cf π/2 and v_s = 0.01 rad/s.
model:
  links:
    - {mass: 0.6416937799349799, length: 0.2, com_along: 0.18375903900107404, inertia_com: 0.0029580997252385555}
    - {mass: 0.616044572365575, length: 0.3, com_along: 0.2940923679860909, inertia_com: 0.0}
  joints:
    - {type: active, rotor_inertia: 0.0042730309183381075, viscous: 0.001, coulomb: 0.14608405839192537}
    - {type: active, rotor_inertia: 0.004173658106283733, viscous: 0.001, coulomb: 0.12252211349000193}
  gravity: [9.81, 0.0]
  coulomb_smoothing_velocity: 0.01
  coulomb_shape: atan
