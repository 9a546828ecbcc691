# expect: controller.adaptation.forget
name: bad
robot:
  preset: paper_arm
controller:
  adaptation:
    parameters: [m2]
    forget: 0.99 #<<
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
