# expect: controller.alternate: the alternate coordinates [theta] (by default)
name: bad
robot:
  links: [{mass: 1.0, length: 0.3}, {mass: 1.0, length: 0.3}, {mass: 1.0, length: 0.3}]
  joints: [{type: active}, {type: active}, {type: passive}]
controller:
  coordinates: [x, y, theta]
  controlled: [x, y]
  singularity_policy: brake
reference:
  - {type: step, final: 0.3}
  - {type: step, final: 0.2}
initial:
  q: [0.3, 1.0, 0.5]
duration: 0.1
