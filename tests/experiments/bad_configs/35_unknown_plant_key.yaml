# expect: plant.tipmass
name: bad
robot:
  preset: paper_arm
plant:
  tipmass: 0.5 #<<
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
