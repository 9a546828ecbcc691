model:
  model_file: cycle_a.yaml
