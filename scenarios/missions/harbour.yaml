name: harbour
description: >-
  A waypoint mission planned in QGroundControl (harbour.plan, written by hand in its format),
  home in the harbour of Trondheim (63.44 N, 10.39 E) and four waypoints, the leg after the
  first at 1.5 m/s and back to 1 m/s from the third; the vessel slows before the corners its
  turning rate cannot take at the leg's speed (docs/paths.md).
duration: 320
control_period: 0.01
initial_state: {x: 0, y: 0, psi_deg: 0, u: 1, v: 0, r: 0}  # at home, cruising north
path:
  type: mission
  file: harbour.plan
  corner_radius: 8  # m: each fillet passes inside its acceptance circle, R (1/cos(chi/2) - 1) < radius
environment:
  disturbance: {preset: paper-weak}
controller:
  type: aftc
  u_d: 1.0
  speed: {slow_at_corners: true, r_max: 0.16}
  aftc:
    fcdo_boundary_layer: 0.5  # N s, as the paper scenarios (docs/reproduction.md)
output:
  record_every: 10
