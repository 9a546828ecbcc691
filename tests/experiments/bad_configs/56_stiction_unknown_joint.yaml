# expect: plant.stiction.q3
name: bad
robot:
  preset: paper_arm
plant:
  coulomb: [0.3, 0.1]
  stiction:
    q3: {static: 0.5} #<<
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
