# expect: plant.integrator
name: bad
robot:
  preset: paper_arm
plant:
  integrator: rk4 #<<
  coulomb: [0.3, 0.0]
  stiction:
    q1: {model: switching, static: 0.45}
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
