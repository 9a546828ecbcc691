# An identification log with the realistic encoders (see README.md in this folder): multi-sine torque on joint 1 (open loop, within 4 N m), with the
# brake engaged in three segments so that the locked arm is seen at several psi, and released
# in between so that the passive row and the coupling are excited. Ideal sensors.
name: excite_realistic
description: "Excitation for identification: multi-sine torque (4 N m), brake ON/OFF segments, encoder quantisation"
robot:
  preset: paper_arm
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
sensors:
  encoder_counts: [400000, 10000]
duration: 10.0
