# expect: plant.fixed_step
name: bad
robot:
  preset: paper_arm
plant:
  integrator: rk4
  fixed_step: 1.0e-12 #<<
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
