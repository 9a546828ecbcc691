model:
  model_file: cycle_b.yaml
