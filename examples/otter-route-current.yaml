# The 6-DOF Otter (docs/vessels.md) following a waypoint route with LOS-PID, in a 0.3 m/s current
# setting east, seen through GNSS and compass noise (the gnss-compass sensor set).
name: otter-route-current
duration: 300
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
  type: los-pid
  u_d: 1.5
  los_pid:
    guidance: {law: ilos}
sensors:
  preset: gnss-compass
  seed: 3
output:
  record_every: 10
