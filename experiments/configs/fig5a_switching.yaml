# fig5a_stiction with the stick/slip switching model instead of LuGre's bristles: the same
# sliding and static levels and Stribeck curve; a joint at rest is held exactly until the torque
# on it reaches its static level, events located by CVODE (README.md in this folder). Not stiff:
# Adams. bench_plant times this run beside fig5a_stiction.
name: fig5a_switching
description: "Step response, y controlled (Fig. 5a), realistic sensors, friction that sticks (stick/slip switching)"
robot:
  preset: paper_arm
controller:
  type: operational
  controlled: [y]
  pole: 10          # triple pole at -10 rad/s (the paper does not give it)
reference:
  - type: step
    initial: start
    final: 0.05
    time: 0.0
initial:
  tip: [0.4, 0.0]
  elbow: positive   # psi > 0
plant:
  integrator: cvode_adams      # no bristles: not stiff
  coulomb: [0.3, 0.005]        # unmodelled: harmonic-drive friction (joint 1), bearing drag (joint 2)
  stiction:                    # the sliding levels above, sticking up to `static` N m
    q1: {model: switching, static: 0.45, stribeck_velocity: 0.01}
    q2: {model: switching, static: 0.008, stribeck_velocity: 0.01}
sensors:
  encoder_counts: [400000, 10000]   # 1000-line motor encoder x4 x 1:100 drive; 2500-line x4 on joint 2
  velocity: filtered_difference
  velocity_cutoff: 20          # Hz; one count per sample on joint 2 is 0.31 rad/s of raw difference
actuator:
  quantization: 0.01           # N m, a 12-bit DAC over +-20 N m
  torque_limit: [30.0]
sample_time: 0.002
duration: 3.0
seed: 1
