# Realistic variant (see README.md in this folder for the values). Fig. 5b: x controlled (y compensates), step from x = 0.40 m to 0.45 m, perfect sensors.
name: fig5b_realistic
description: "Step response, x controlled (Fig. 5b), realistic sensors and friction"
robot:
  preset: paper_arm
controller:
  type: operational
  controlled: [x]
  pole: 10
reference:
  - type: step
    initial: start
    final: 0.45
    time: 0.0
initial:
  tip: [0.4, 0.0]
  elbow: positive
plant:
  coulomb: [0.3, 0.005]        # unmodelled: harmonic-drive friction (joint 1), bearing drag (joint 2)
sensors:
  encoder_counts: [400000, 10000]   # 1000-line motor encoder x4 x 1:100 drive; 2500-line x4 on joint 2
  velocity: filtered_difference
  velocity_cutoff: 20          # Hz; one count per sample on joint 2 is 0.31 rad/s of raw difference
actuator:
  quantization: 0.01           # N m, a 12-bit DAC over +-20 N m
  torque_limit: [30.0]
sample_time: 0.002
duration: 3.0
seed: 1
