# A small Monte Carlo sweep for the MPI test: 2 scenarios x 2 models x 2 draws, 1 s runs.
name: mpi_small
base: ../../../experiments/configs/fig5a_realistic.yaml
samples: 2
seed: 11
axes:
  - {key: plant.tip_mass, values: [0.0, 0.5], labels: [nominal, tipload]}
  - name: model
    options:
      - {label: fixed}
      - {label: adaptive, set: {controller.adaptation: {estimator: rls, parameters: [mt]}}}
  - {key: plant.scale.mass2, uniform: [0.95, 1.05]}
  - {key: duration, values: [1.0]}
