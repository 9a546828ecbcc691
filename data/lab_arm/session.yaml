# The simulated lab session behind session.csv. The "true" arm differs from the paper's
# (nominal.yaml): m2 = 1.2 kg (a gripper on the second link), J_M = 0.25 kg m^2 and
# D1 = 2.6 N m s/rad (a stiffer, draggier drive). Realistic encoders, a controller that is not
# exactly periodic (±0.3 ms jitter on a 2 ms period).
# Regenerate: passivearm run data/lab_arm/session.yaml -o out/data
#             passivearm export out/data/lab_session.h5 --map data/lab_arm/map.yaml --digits 8 \
#                 -o data/lab_arm/session.csv
name: lab_session
description: "Lab arm identification session (simulated): multi-sine on joint 1, brake cycles on joint 2"
robot:
  links:
    - {mass: 2.0, length: 0.3}
    - {mass: 1.2, length: 0.3}
  joints:
    - {type: active, rotor_inertia: 0.25, viscous: 2.6}
    - {type: passive}
controller:
  type: excitation
  excitation_amplitude: [4.0]
  excitation_frequencies: [0.2, 0.45, 0.8, 1.3, 2.1, 3.3]
initial:
  q: [0.0, 1.0]
brakes:
  - {time: 0.0, engaged: [q2]}
  - {time: 2.0, engaged: []}
  - {time: 4.0, engaged: [q2]}
  - {time: 6.0, engaged: []}
  - {time: 8.0, engaged: [q2]}
  - {time: 10.0, engaged: []}
sensors:
  encoder_counts: [400000, 10000]
sample_jitter: 0.0003
duration: 12.0
seed: 3
