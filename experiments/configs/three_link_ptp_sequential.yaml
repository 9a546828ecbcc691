# Beyond two links: one actuator (joint 1) and two passive joints, positioned point-to-point by
# releasing the brakes one at a time (paper §2.2): (i) brakes on, joint 1 accelerates; (ii) only
# joint 2's brake off, joint 2 to its goal; (ii') only joint 3's brake off, joint 3 to its goal;
# (iii) brakes on, joint 1 to its goal.
name: three_link_ptp_sequential
description: "3-link arm, 1 active + 2 passive joints, sequential brake release"
robot:
  links:
    - {mass: 2.0, length: 0.3}
    - {mass: 1.0, length: 0.25}
    - {mass: 0.6, length: 0.2}
  joints:
    - {type: active, rotor_inertia: 0.24, viscous: 2.2}
    - {type: passive}
    - {type: passive}
controller:
  type: point_to_point
  goal: [0.6, 0.8, -0.6]
  accelerate_time: 0.2
  start_velocity: 0.5
  passive_time: 1.2
  active_time: 1.0
  pole: 10
initial:
  q: [0.0, 1.2, -0.2]
duration: 4.8
