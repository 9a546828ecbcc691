# fig5a_realistic with friction that sticks (LuGre) on both joints of the plant: static levels
# 1.5 (joint 1) and 1.6 (joint 2) times the sliding ones, stiff bristles (README.md in this
# folder). The controller's model knows neither; bench_plant times this run.
name: fig5a_stiction
description: "Step response, y controlled (Fig. 5a), realistic sensors, friction that sticks"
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
  integrator: cvode_bdf        # the bristles are stiff (sigma0 |qd| / g up to 1e6 1/s on joint 2)
  rtol: 1.0e-10                # results as far from rtol 1e-13 as rtol 1e-12 is (one encoder count)
  atol: 1.0e-10
  restart: cold                # BDF restarted cold each sample: about half the time of continued
  coulomb: [0.3, 0.005]        # unmodelled: harmonic-drive friction (joint 1), bearing drag (joint 2)
  stiction:                    # the sliding levels above, sticking up to `static` N m
    q1: {static: 0.45, stribeck_velocity: 0.01, stiffness: 10000, damping: 100}
    q2: {static: 0.008, stribeck_velocity: 0.01, stiffness: 1000, damping: 5}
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
