name: straight-sway
description: >-
  The guidance comparison on a straight line (docs/guidance.md, "Comparison"), a north-going
  line, the vessel 5 m off it, and a constant 15 N sway force, the stand-in for a 0.3 m/s current
  at 30 degrees to the path (its cross component 0.15 m/s = 15 N / d22) until the plant has
  currents. Choose the law with --set controller.los_pid.guidance.law=...
duration: 300
control_period: 0.01
vessel: {preset: paper-usv}
initial_state: {x: 0, y: 5, psi_deg: 0, u: 1}
path: {type: straight, heading_deg: 0}
environment: {disturbance: {v: {constant: 15}}}
controller:
  type: los-pid
  u_d: 1
  aftc: {profile: paper, fcdo_boundary_layer: 0.5}  # the paper's IALOS and laws, as the paper scenarios
output: {record_every: 10}
