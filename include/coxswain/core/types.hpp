#pragma once
// Small value types shared by every room. SI units, radians, NED frame
// (x north, y east, psi from north, clockwise positive), as eqs. (1)-(3).

namespace coxswain {

/// Full 3-DOF state: pose eta = [x, y, psi] (m, m, rad) and body velocity nu = [u, v, r]
/// (m/s, m/s, rad/s).
struct VesselState {
  double x = 0.0;
  double y = 0.0;
  double psi = 0.0;
  double u = 0.0;
  double v = 0.0;
  double r = 0.0;
};

/// What a controller may see: the measured state at time t. Same fields as VesselState, kept as
/// its own type so that no truth beyond the state (disturbance, deviation) can slip in. With the
/// sensor model off it holds the true state, and atan2(v, u) of it the true sideslip.
struct Measurement {
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
  double psi = 0.0;
  double u = 0.0;
  double v = 0.0;
  double r = 0.0;
};

/// Control inputs of the underactuated vessel: surge force (N) and yaw moment (N m).
struct Wrench {
  double tau_u = 0.0;
  double tau_r = 0.0;
};

/// Disturbance (or any generalized force) in the three body axes: N, N, N m.
struct BodyForce {
  double u = 0.0;
  double v = 0.0;
  double r = 0.0;
};

/// An irrotational ocean current at one instant: speed (m/s) and the direction it flows towards
/// (rad, from north, clockwise; NED).
struct CurrentVelocity {
  double speed = 0.0;
  double direction = 0.0;
};

}  // namespace coxswain
