# Written by experiments/python/calibration/calibrate_hardware.py --seed 1 --samples 240 --refine 100 --starts 4
# (docs/hardware_profile.md): the realistic config with the calibrated error sources.
actuator:
  noise:
  - 0.01
  quantization: 0.01
  torque_limit:
  - 30.0
  ripple:
  - 0.01423
  ripple_cycles:
  - 5000
controller:
  accelerate_time: 0.2
  active_time: 1.0
  goal:
  - 0.8
  - 0.9
  passive_time: 1.0
  pole: 10
  start_velocity: 0.5
  type: point_to_point
description: fig2_ptp on the calibrated hardware profile (docs/hardware_profile.md)
duration: 3.0
initial:
  q:
  - -0.2
  - 1.6
name: hardware_fig2_ptp
plant:
  coulomb:
  - 0.6748
  - 0.001046
robot:
  preset: paper_arm
sample_time: 0.002
seed: 1
sensors:
  encoder_counts:
  - 400000
  - 3204
  position_noise:
  - 2.0e-06
  - 0.000297
  velocity: filtered_difference
  velocity_cutoff: 20
  eccentricity:
  - 0.0
  - 0.000106
