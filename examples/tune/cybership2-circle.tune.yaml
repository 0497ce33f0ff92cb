# AFTC for CyberShip II (the full model of Skjetne, Smogeli & Fossen 2004) on a circle, from the
# gains the robust profile derives for it: no start is given, so each `auto` gain starts at its
# rule's value (summary.json aftc_resolved; docs/tune.md, docs/tuning.md). 16 draws of the start,
# the model deviation and the current (speed 0-0.08 m/s, any direction) for the tuner, 16 held out.
#   coxswain tune examples/tune/cybership2-circle.tune.yaml --out out/tune-cs2
name: cybership2-circle
seed: 7
budget: 300
scenarios:
  - scenario: cybership2-circle.yaml
    draws: 16
    held_out: 16
    vary:
      initial_state.y: {uniform: [-4, 0]}
      vessel.deviation.k_r: {uniform: [-0.2, 0.2]}
      environment.current.speed: {uniform: [0, 0.08]}
      environment.current.direction_deg: {uniform: [0, 360]}
parameters:
  - {key: controller.aftc.Delta, min: 0.5, max: 20, scale: log}
  - {key: controller.aftc.k_psi, min: 0.05, max: 10, scale: log}
  - {key: controller.aftc.k_r, min: 0.1, max: 50, scale: log}
  - {key: controller.aftc.k_u, min: 0.5, max: 100, scale: log}
  # The FCDO's sign gains bound the disturbance it expects (eq. 28), here up to CyberShip II's
  # actuator limits (2 N, 1.5 N m).
  - {key: controller.aftc.d_bar_u, min: 0, max: 2}
  - {key: controller.aftc.d_bar_r, min: 0, max: 1.5}
objective:
  terms: {iea_ye: 1, rms_ye_tail: 50, chatter_tau_u: 20, chatter_tau_r: 50}
  aggregate: percentile
  percentile: 90
optimizer:
  global: {algorithm: crs2_lm, fraction: 0.6}
  local: {algorithm: bobyqa, initial_step: 0.1}
