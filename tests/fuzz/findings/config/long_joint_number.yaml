# expect: brakes[0].engaged[0]
name: bad
robot:
  preset: paper_arm
controller:
  controlled: [y]
  pole: 10
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
brakes:
  - {time: 0.0, engaged: [q18888888888888888888888888888888888888888888888888888888888888888888888888888]} #<<
