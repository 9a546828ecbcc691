# expect: expected a file name of
name: "bad\u202Eeman" #<<
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
