# expect: robot.joints
name: bad
robot:
  links:
    - {mass: 2.0, length: 0.3}
    - {mass: 1.0, length: 0.3}
    - {mass: 1.0, length: 0.3}
  joints: #<<
    - {type: active}
    - {type: passive}
    - {type: passive}
controller:
  controlled: [y]
  pole: 10
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
