# Written by experiments/python/calibration/calibrate_hardware.py --seed 1 --samples 240 --refine 100 --starts 4
# (docs/hardware_profile.md): the realistic config with the calibrated error sources.
actuator:
  quantization: 0.01
  torque_limit:
  - 30.0
  noise:
  - 0.01
  ripple:
  - 0.01423
  ripple_cycles:
  - 5000
controller:
  controlled:
  - y
  pole: 10
  type: operational
description: fig5a on the calibrated hardware profile (docs/hardware_profile.md)
duration: 3.0
initial:
  elbow: positive
  tip:
  - 0.4
  - 0.0
name: hardware_fig5a
plant:
  coulomb:
  - 0.6748
  - 0.001046
reference:
- final: 0.05
  initial: start
  time: 0.0
  type: step
robot:
  preset: paper_arm
sample_time: 0.002
seed: 1
sensors:
  encoder_counts:
  - 400000
  - 3204
  velocity: filtered_difference
  velocity_cutoff: 20
  eccentricity:
  - 0.0
  - 0.000106
  position_noise:
  - 2.0e-06
  - 0.000297
