# CyberShip II (Skjetne, Smogeli & Fossen 2004; preset cybership2, the full 3-DOF model) following
# a circle of 10 m radius at 0.4 m/s under AFTC (robust profile, gains derived from the vessel),
# with a slowly varying body-frame disturbance. The scenario of the tuning example
# cybership2-circle.tune.yaml (docs/tune.md). The 3-DOF plant has no current yet: the
# disturbance below stands in for one.
name: cybership2-circle
duration: 120
control_period: 0.01
vessel:
  preset: cybership2
  deviation: {k_u: 0.1, k_v: 0.1, k_r: 0.1}
environment:
  disturbance:
    u: {constant: 0.1, terms: [{amplitude: 0.05, omega: 0.2, phase: 0}]}
    v: {constant: 0.05, terms: [{amplitude: 0.05, omega: 0.15, phase: 1}]}
    r: {constant: 0.02, terms: [{amplitude: 0.02, omega: 0.3, phase: 0}]}
initial_state: {x: 0, y: -2, psi_deg: 90, u: 0.4, v: 0, r: 0}
path: {type: circle, cx: 0, cy: 10, radius: 10, start_angle_deg: -90, direction: counterclockwise}
controller:
  type: aftc
  u_d: 0.4
output:
  record_every: 10
