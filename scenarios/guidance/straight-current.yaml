name: straight-current
description: >-
  The guidance comparison on a straight line (docs/guidance.md, "Comparison") in the current
  issue 12 asks for, a north-going line, the vessel 5 m off it, and a constant irrotational
  current of 0.3 m/s flowing at 30 degrees to the path (towards 030, docs/model.md "Currents"),
  so 0.15 m/s across it. Choose the law with --set controller.los_pid.guidance.law=...
duration: 300
control_period: 0.01
vessel: {preset: paper-usv}
initial_state: {x: 0, y: 5, psi_deg: 0, u: 1}
path: {type: straight, heading_deg: 0}
environment: {current: {speed: 0.3, direction_deg: 30}}
controller:
  type: los-pid
  u_d: 1
  aftc: {profile: paper, fcdo_boundary_layer: 0.5}  # the paper's IALOS and laws, as the paper scenarios
output: {record_every: 10}
