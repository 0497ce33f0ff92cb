# CyberShip II with its full nonlinear model (Skjetne, Smogeli & Fossen 2004; docs/vessels.md)
# on a 5 m circle at 0.3 m/s under LOS-PID, which is given the diagonal nominal model only.
name: cybership2-circle
duration: 200
control_period: 0.01
vessel:
  preset: cybership2
initial_state: {x: 0, y: 0, psi_deg: 90, u: 0.3}
path:
  type: circle
  cx: 0
  cy: 5
  radius: 5
  start_angle_deg: 180
  direction: clockwise
controller:
  type: los-pid
  u_d: 0.3
  los_pid:
    guidance: {Delta: 1}   # m: lookahead for a 1.255 m craft on a 5 m circle (rms y_e tail 0.69 m)
output:
  record_every: 10
