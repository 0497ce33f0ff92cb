# LOS-PID for the Otter on the route of otter-waypoints-aftc.tune.yaml, in the same drawn currents
# and starts, from the baseline's defaults as the start (docs/tune.md, docs/controllers.md).
# Worst case over the draws.
#   coxswain tune examples/tune/otter-waypoints-los-pid.tune.yaml --out out/tune-otter-lospid
name: otter-waypoints-los-pid
seed: 11
budget: 150
scenarios:
  - scenario: otter-waypoints.yaml
    controller: los-pid
    draws: 6
    held_out: 6
    vary:
      initial_state.y: {uniform: [-15, -5]}
      environment.current.speed: {uniform: [0, 0.5]}
      environment.current.direction_deg: {uniform: [0, 360]}
parameters:
  - {key: controller.los_pid.guidance.Delta, min: 1, max: 30, scale: log}
  - {key: controller.los_pid.guidance.sigma, min: 0.02, max: 2, scale: log}
  - {key: controller.los_pid.omega_psi, min: 0.1, max: 10, scale: log}
  - {key: controller.los_pid.zeta_psi, min: 0.3, max: 3, scale: log}
  - {key: controller.los_pid.omega_u, min: 0.1, max: 10, scale: log}
objective:
  terms: {iea_ye: 1, rms_ye_tail: 100, tv_tau_u: 0.02, tv_tau_r: 0.05}
  aggregate: worst
optimizer:
  global: {algorithm: crs2_lm, fraction: 0.6}
  local: {algorithm: bobyqa, initial_step: 0.1}
