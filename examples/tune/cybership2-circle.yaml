# CyberShip II (Skjetne, Smogeli & Fossen 2004; preset cybership2, the full 3-DOF model) following
# a circle of 10 m radius at 0.4 m/s under AFTC (robust profile, gains derived from the vessel)
# in a current of 0.05 m/s (0.4 m/s at full scale, 1:70). The scenario of the tuning example
# cybership2-circle.tune.yaml (docs/tune.md), which draws the current's speed and direction.
name: cybership2-circle
duration: 120
control_period: 0.01
vessel:
  preset: cybership2
  deviation: {k_u: 0.1, k_v: 0.1, k_r: 0.1}
environment:
  current: {speed: 0.05, direction_deg: 45}
initial_state: {x: 0, y: -2, psi_deg: 90, u: 0.4, v: 0, r: 0}
path: {type: circle, cx: 0, cy: 10, radius: 10, start_angle_deg: -90, direction: counterclockwise}
controller:
  type: aftc
  u_d: 0.4
output:
  record_every: 10
