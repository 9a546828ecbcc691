# expect: actuator.backlash[0]
name: bad
robot:
  preset: paper_arm
actuator:
  backlash: [0.002] #<<
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
