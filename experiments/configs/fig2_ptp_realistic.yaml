# Realistic variant (experiments/configs/README.md) of Fig. 2 of Arai & Tachi (1991): point-to-point control with brakes, ideal sensors.
# (i) brake on, joint 1 accelerates; (ii) brake off, the passive joint 2 goes to its goal through
# the coupling (eq. 5-7); (iii) brake on, joint 1 goes to its goal.
name: fig2_ptp_realistic
description: "Point-to-point with brakes ON/OFF/ON (Fig. 2), realistic sensors, friction and noise"
robot:
  preset: paper_arm
controller:
  type: point_to_point
  goal: [0.8, 0.9]         # rad: phi, psi
  accelerate_time: 0.2     # period (i)
  start_velocity: 0.5      # rad/s of joint 1 at the end of period (i)
  passive_time: 1.0        # period (ii)
  active_time: 1.0         # period (iii)
  pole: 10
initial:
  q: [-0.2, 1.6]
plant:
  coulomb: [0.3, 0.005]
sensors:
  encoder_counts: [400000, 10000]
  position_noise: [2.0e-6, 1.0e-4]   # rad of electrical noise before the counter; seeds differ per repetition
  velocity: filtered_difference
  velocity_cutoff: 20
actuator:
  quantization: 0.01
  noise: [0.01]
  torque_limit: [30.0]
duration: 3.0
sample_time: 0.002
seed: 1
