# expect: sensors.velocity_cutoff is not in the file: that is its default
name: bad
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
sample_time: 0.1
duration: 0.2
