# CyberShip II (preset cybership2) on a waypoint mission: a 30 m x 20 m survey leg pattern at
# 0.4 m/s, with a body-frame disturbance. The scenario of waypoints-aftc.tune.yaml and
# waypoints-los-pid.tune.yaml (docs/tune.md). The Otter is not a vessel preset yet; CyberShip II
# stands in for it.
name: cybership2-waypoints
duration: 300
control_period: 0.01
vessel:
  preset: cybership2
  deviation: {k_u: 0.1, k_v: 0.1, k_r: 0.1}
environment:
  disturbance:
    u: {constant: 0.1, terms: [{amplitude: 0.05, omega: 0.2, phase: 0}]}
    v: {constant: 0.05, terms: [{amplitude: 0.05, omega: 0.15, phase: 1}]}
    r: {constant: 0.02, terms: [{amplitude: 0.02, omega: 0.3, phase: 0}]}
initial_state: {x: 0, y: -2, psi_deg: 0, u: 0.4, v: 0, r: 0}
path:
  type: waypoints
  points: [[0, 0], [30, 0], [30, 10], [0, 10], [0, 20], [30, 20]]
  corner_radius: 3
  acceptance_radius: 3
controller:
  type: aftc
  u_d: 0.4
  los_pid:
    guidance: {law: ilos, Delta: 5, sigma: 0.25, reference: waypoints}
output:
  record_every: 10
