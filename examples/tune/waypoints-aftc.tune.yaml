# AFTC for CyberShip II on a waypoint mission (the Otter is not a preset yet), from the paper's
# gains as the start (docs/tune.md). Worst case over the draws.
#   coxswain tune examples/tune/waypoints-aftc.tune.yaml --out out/tune-wp-aftc
name: waypoints-aftc
seed: 11
budget: 150
scenarios:
  - scenario: cybership2-waypoints.yaml
    controller: aftc
    draws: 6
    held_out: 6
    vary: &draws
      initial_state.y: {uniform: [-4, 2]}
      vessel.deviation.k_r: {uniform: [-0.2, 0.2]}
      environment.disturbance.u.constant: {uniform: [-0.2, 0.2]}
parameters:
  - {key: controller.aftc.Delta, min: 1, max: 20, scale: log}
  - {key: controller.aftc.k_psi, min: 0.5, max: 30, scale: log}
  - {key: controller.aftc.k_r, min: 0.1, max: 20, scale: log}
  - {key: controller.aftc.k_u, min: 0.5, max: 50, scale: log}
  - {key: controller.aftc.d_bar_u, min: 0, max: 20}
  - {key: controller.aftc.d_bar_r, min: 0, max: 10}
objective:
  terms: {iea_ye: 1, chatter_tau_u: 20, chatter_tau_r: 50}
  aggregate: worst
optimizer:
  global: {algorithm: crs2_lm, fraction: 0.6}
  local: {algorithm: bobyqa, initial_step: 0.1}
