# Figs. 6-7: y rises at a constant 0.1 m/s from rest, then comes back at the same speed. The
# initial acceleration is done with the brake engaged (computed torque on the locked arm, same
# PID on y); the brake is released at 0.3 s and eq. 14 takes over without a bump.
name: fig6_ideal
description: "Tracking a constant-velocity rise and fall of y (Figs. 6-7), ideal sensors"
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
sample_time: 0.002
duration: 3.0
seed: 1
