# Realistic variant (see README.md in this folder for the values). Figs. 6-7: y rises at a constant 0.1 m/s from rest, then comes back at the same speed. The
# initial acceleration is done with the brake engaged (computed torque on the locked arm, same
# PID on y); the brake is released at 0.3 s and eq. 14 takes over without a bump.
name: fig6_realistic
description: "Tracking a constant-velocity rise and fall of y (Figs. 6-7), realistic sensors and friction"
robot:
  preset: paper_arm
controller:
  type: operational
  controlled: [y]
  pole: 10
reference:
  - type: piecewise_linear
    relative: true              # offsets from y at the start
    points: [[0.0, 0.0], [0.8, 0.08], [1.6, 0.0]]
initial:
  tip: [0.4, 0.0]
  elbow: positive
brakes:
  - {time: 0.0, engaged: [q2]}
  - {time: 0.3, engaged: []}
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
