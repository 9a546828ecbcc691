# Identification run of a fully actuated vertical arm: both joints driven by a multi-sine torque,
# gravity in the plane, rotor inertia, viscous and Coulomb friction on every joint. The arm
# swings about its hanging position, which excites the gravity terms at many angles.
name: excite_vertical
description: "Excitation of a vertical 2-link arm, both joints active, friction on every joint"
robot:
  links:
    - {mass: 2.0, length: 0.3}
    - {mass: 1.0, length: 0.3}
  joints:
    - {type: active, rotor_inertia: 0.05, viscous: 0.8, coulomb: 0.3}
    - {type: active, rotor_inertia: 0.01, viscous: 0.2, coulomb: 0.1}
  gravity: [0.0, -9.81]
  coulomb_smoothing_velocity: 0.01
controller:
  type: excitation
  excitation_amplitude: [10.0, 3.0]
  excitation_frequencies: [0.2, 0.45, 0.8, 1.3, 2.1, 3.3]
initial:
  q: [-1.5707963267948966, 0.0]
duration: 20.0
