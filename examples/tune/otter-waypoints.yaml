# The 6-DOF Otter (preset otter, docs/vessels.md) on a waypoint route at 1.5 m/s in a 0.3 m/s
# current setting east: the scenario of otter-waypoints-aftc.tune.yaml and
# otter-waypoints-los-pid.tune.yaml (docs/tune.md), which draw the current's speed and direction.
name: otter-waypoints
duration: 200
control_period: 0.01
vessel:
  preset: otter
initial_state: {x: 0, y: -10, psi_deg: 0, u: 1.5}
path:
  type: waypoints
  points: [[0, 0], [100, 0], [100, 80], [0, 80]]
  corner_radius: 10
  acceptance_radius: 8
environment:
  current: {speed: 0.3, direction_deg: 90}
controller:
  type: aftc
  u_d: 1.5
  los_pid:
    guidance: {law: ilos}
output:
  record_every: 10
