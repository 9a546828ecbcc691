# A robustness sweep: the Fig. 5a step (realistic sensors) with payloads from 0 to 1 kg at the
# tip, the nominal model against the adaptive law (RLS on the tip mass), and the second link's
# mass drawn within ±20% — 5 payloads x 2 models x 20 draws = 200 runs.
#   passivearm sweep experiments/sweeps/fig5a_payload.yaml -o out/fig5a_payload
#   passivearm table out/fig5a_payload --by plant.tip_mass
name: fig5a_payload
base: ../configs/fig5a_realistic.yaml
samples: 20
seed: 1
axes:
  - key: plant.tip_mass
    values: [0.0, 0.25, 0.5, 0.75, 1.0]
  - name: model
    options:
      - {label: nominal}
      - {label: adaptive, set: {controller.adaptation: {estimator: rls, parameters: [mt]}}}
  - key: plant.scale.mass2
    uniform: [0.8, 1.2]
paper:
  - {where: {plant.tip_mass: "0.0"}, metric: "steady_state_error_measured[y]", value: 0.14e-3}
  - {where: {plant.tip_mass: "0.5"}, metric: "steady_state_error_measured[y]", value: 0.24e-3}
