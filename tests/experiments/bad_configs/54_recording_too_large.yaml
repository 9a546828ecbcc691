# expect: expected a recording of at most 2048 MiB (--allow-large lifts it)
name: bad
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
sample_time: 0.0001
duration: 2000 #<<
