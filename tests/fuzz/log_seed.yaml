# A short excitation run: its result file is the HDF5 log target's seed (made by the test).
name: log_seed
robot:
  preset: paper_arm
controller:
  type: excitation
  excitation_amplitude: [0.5]
  excitation_frequencies: [1.0, 2.5]
reference: []
initial:
  tip: [0.4, 0.0]
duration: 0.05
