# Beyond two links: joints 1 and 2 active, joint 3 passive. The tip's x and y are controlled
# (a smooth 2 cm move in each), the tip orientation theta compensates (eq. 13-15 with r = 2).
name: three_link_xy
description: "3-link arm, 2 active + 1 passive, x and y controlled, orientation compensating"
robot:
  links:
    - {mass: 2.0, length: 0.3}
    - {mass: 1.0, length: 0.25}
    - {mass: 0.6, length: 0.2}
  joints:
    - {type: active, rotor_inertia: 0.24, viscous: 2.2}
    - {type: active, rotor_inertia: 0.05, viscous: 0.5}
    - {type: passive}
controller:
  type: operational
  coordinates: [x, y, theta]
  controlled: [x, y]
  pole: 10
reference:
  - {type: polynomial, start: start, goal: 0.115, time: 0.0, end_time: 1.0}
  - {type: polynomial, start: start, goal: 0.238, time: 0.0, end_time: 1.0}
initial:
  q: [0.0, 1.6, 1.7]   # folded enough for a strong coupling (normalised measure about 0.3)
duration: 3.0
