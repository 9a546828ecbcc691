# Fig. 2 of Arai & Tachi (1991): point-to-point control with brakes, ideal sensors.
# (i) brake on, joint 1 accelerates; (ii) brake off, the passive joint 2 goes to its goal through
# the coupling (eq. 5-7); (iii) brake on, joint 1 goes to its goal.
name: fig2_ptp_ideal
description: "Point-to-point with brakes ON/OFF/ON (Fig. 2), ideal sensors"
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
duration: 3.0
sample_time: 0.002
seed: 1
