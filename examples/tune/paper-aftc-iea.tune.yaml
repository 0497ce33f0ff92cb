# paper-aftc.tune.yaml with the cross-track error alone as the objective: the paper's own measure,
# for the comparison with the published gains in docs/tuning.md. The same cases, draws, gains,
# bounds and optimizer; only the chattering term is dropped.
#   coxswain tune examples/tune/paper-aftc-iea.tune.yaml --out out/tune-paper-iea
name: paper-aftc-iea
seed: 2022
budget: 200
scenarios:
  - scenario: paper/straight-weak
    draws: 3
    held_out: 3
    vary: &draws
      initial_state.y: {uniform: [2, 8]}
      vessel.deviation.k_r: {uniform: [0, 0.2]}
  - scenario: paper/straight-strong
    draws: 3
    held_out: 3
    vary: *draws
  - scenario: paper/curve-weak
    draws: 3
    held_out: 3
    vary: *draws
  - scenario: paper/curve-strong
    draws: 3
    held_out: 3
    vary: *draws
parameters:
  # Guidance (IALOS, eqs. 17-19) and the yaw and surge loops (eqs. 38, 54, 67); start: the
  # scenario's value, i.e. the paper's gain.
  - {key: controller.aftc.Delta, min: 2, max: 40, scale: log}
  - {key: controller.aftc.k_beta, min: 0.5, max: 30, scale: log}
  - {key: controller.aftc.k_psi, min: 1, max: 50, scale: log}
  - {key: controller.aftc.k_r, min: 1, max: 100, scale: log}
  - {key: controller.aftc.k_u, min: 2, max: 100, scale: log}
objective:
  # IEA(y_e) alone (the paper's Tables 1-4 report IEAs).
  terms: {iea_ye: 1}
  penalty: 1.0e6
  aggregate: mean
optimizer:
  global: {algorithm: crs2_lm, fraction: 0.6}
  local: {algorithm: bobyqa, initial_step: 0.1}
