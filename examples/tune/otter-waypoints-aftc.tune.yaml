# AFTC for the Otter on a waypoint route in a current (otter-waypoints.yaml), from the gains the
# robust profile derives for the Otter: no start is given, so each `auto` gain starts at its
# rule's value (summary.json aftc_resolved; docs/tune.md, docs/tuning.md). The current's speed and
# direction and the start are drawn: 6 draws for the tuner, 6 held out; the worst case over them.
#   coxswain tune examples/tune/otter-waypoints-aftc.tune.yaml --out out/tune-otter-aftc
name: otter-waypoints-aftc
seed: 11
budget: 150
scenarios:
  - scenario: otter-waypoints.yaml
    controller: aftc
    draws: 6
    held_out: 6
    vary:
      initial_state.y: {uniform: [-15, -5]}
      environment.current.speed: {uniform: [0, 0.5]}
      environment.current.direction_deg: {uniform: [0, 360]}
parameters:
  - {key: controller.aftc.Delta, min: 2, max: 30, scale: log}
  - {key: controller.aftc.k_psi, min: 0.1, max: 10, scale: log}
  - {key: controller.aftc.k_r, min: 5, max: 1000, scale: log}
  - {key: controller.aftc.k_u, min: 5, max: 1000, scale: log}
  - {key: controller.aftc.d_bar_u, min: 0, max: 50}
  - {key: controller.aftc.d_bar_r, min: 0, max: 30}
objective:
  # Cross-track error over the route and at its end, and the actuator activity (the Otter's
  # propellers: total variation of the thrust and of the yaw moment).
  terms: {iea_ye: 1, rms_ye_tail: 100, tv_tau_u: 0.02, tv_tau_r: 0.05}
  aggregate: worst
optimizer:
  global: {algorithm: crs2_lm, fraction: 0.6}
  local: {algorithm: bobyqa, initial_step: 0.1}
