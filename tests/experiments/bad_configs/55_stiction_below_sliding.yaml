# expect: plant.stiction.q1.static
name: bad
robot:
  preset: paper_arm
plant:
  coulomb: [0.3, 0.0]
  stiction:
    q1: {static: 0.2} #<<
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
