# LOS-PID for CyberShip II on the same waypoint mission as waypoints-aftc.tune.yaml, from the
# baseline's defaults as the start (docs/tune.md, docs/controllers.md). Worst case over the draws.
#   coxswain tune examples/tune/waypoints-los-pid.tune.yaml --out out/tune-wp-lospid
name: waypoints-los-pid
seed: 11
budget: 150
scenarios:
  - scenario: cybership2-waypoints.yaml
    controller: los-pid
    draws: 6
    held_out: 6
    vary:
      initial_state.y: {uniform: [-4, 2]}
      vessel.deviation.k_r: {uniform: [-0.2, 0.2]}
      environment.disturbance.u.constant: {uniform: [-0.2, 0.2]}
parameters:
  - {key: controller.los_pid.guidance.Delta, min: 1, max: 20, scale: log}
  - {key: controller.los_pid.omega_psi, min: 0.1, max: 5, scale: log}
  - {key: controller.los_pid.zeta_psi, min: 0.3, max: 3, scale: log}
  - {key: controller.los_pid.omega_u, min: 0.1, max: 5, scale: log}
objective:
  terms: {iea_ye: 1, chatter_tau_u: 20, chatter_tau_r: 50}
  aggregate: worst
optimizer:
  global: {algorithm: crs2_lm, fraction: 0.6}
  local: {algorithm: bobyqa, initial_step: 0.1}
