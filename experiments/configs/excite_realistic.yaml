# An identification log with the realistic encoders (README.md in this folder): a multi-sine
# torque on joint 1 (open loop, within 4 N m), the brake engaged in five segments so that the
# locked arm is seen at several psi, and released in between so that the passive row and the
# coupling are excited; 20 s, so that with the encoders' quantisation and 0.05 N m of noise on
# the logged torque the equation-error fit keeps the base parameters within 2%.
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
  - {time: 10.0, engaged: []}
  - {time: 12.0, engaged: [q2]}
  - {time: 14.0, engaged: []}
  - {time: 16.0, engaged: [q2]}
  - {time: 18.0, engaged: []}
sensors:
  encoder_counts: [400000, 10000]
duration: 20.0
