# expect: actuator.gear_stiffness[1]
name: bad
robot:
  preset: paper_arm
actuator:
  gear_stiffness: [500.0, 500.0] #<<
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
