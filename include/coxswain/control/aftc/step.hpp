#pragma once
// AFTC's states and one update's record: the paper's states (AftcLawState), the robust units'
// (AftcUnitsState), and the intermediate quantities of an update, all from the states at its
// start (so that they match the measurement it was given). Read by the Lyapunov monitor and tests.
#include "coxswain/control/aftc/actuator_lag.hpp"
#include "coxswain/control/aftc/beta_windup_guard.hpp"
#include "coxswain/control/aftc/command_filter.hpp"
#include "coxswain/control/aftc/course_to_heading.hpp"
#include "coxswain/control/aftc/noise_filter.hpp"
#include "coxswain/control/aftc/side_force_channel.hpp"
#include "coxswain/filter/tracking_differentiator.hpp"
#include "coxswain/guidance/ialos.hpp"
#include "coxswain/observer/fcdo.hpp"

namespace coxswain {

/// The states of the paper's law. Only the differentiator selected by `differentiator` moves; the
/// other keeps its reset value.
struct AftcLawState {
  IalosState guidance;             ///< theta, beta_hat, psi_d_unwrapped
  Td3State td3;                    ///< v1, v2, v3 of eq. (47)
  Td2State td2;                    ///< v4, v5 of eq. (48)
  CascadedFilterState psi_filter;  ///< first-order replacement of TD3
  double vartheta_filter = 0.0;    ///< first-order replacement of TD2
  FcdoState fcdo;                  ///< p_hat
  double Theta_r_hat = 0.0;        ///< eq. (51)
  double Theta_u_hat = 0.0;        ///< eq. (64)
  double zeta_r = 0.0;             ///< eq. (52) (N m s)
  double zeta_u = 0.0;             ///< eq. (65) (N s)
  /// Equal when every state is equal.
  bool operator==(const AftcLawState&) const = default;
};

/// The states of the robust units that have any (the others are functions of the period).
struct AftcUnitsState {
  CourseToHeading::State course_to_heading;  ///< the course's low pass, the steady turn's root
  SideForceChannel::State side_force;        ///< the side-force channel's filters
  ActuatorLag::State actuator_lag;           ///< the force produced
  BetaWindupGuard::State beta_windup_guard;  ///< the time since the guard last acted
  CommandFilter::State command_filter;       ///< the last filtered command
  NoiseFilter::State noise_filter;           ///< the filtered d_hat and psi_dc''
  /// Equal when every state is equal.
  bool operator==(const AftcUnitsState&) const = default;
};

/// Every state the controller integrates.
struct AftcState : AftcLawState {
  AftcUnitsState units;  ///< the robust units' states
  /// Equal when every state is equal.
  bool operator==(const AftcState&) const = default;
};

/// The robust units' part of one update (zero where a unit is off).
struct AftcUnitsStep {
  double beta_m = 0.0;               ///< the heading correction subtracted from psi_d (rad)
  CourseToHeading::Output course;    ///< its sideslip before the low pass, the steady turn's root
  double side_force_estimate = 0.0;  ///< the external sway force of the FCDO's estimate (N)
  double side_force = 0.0;           ///< the side force the correction takes (N)
};

/// One update's intermediate quantities.
struct AftcStep {
  AftcState state;             ///< the states the update started from
  IalosOutput guidance;        ///< eqs. (7)-(19)
  FcdoEstimate fcdo;           ///< eqs. (27), (29); zero when use_fcdo is off
  Derivative2 psi_dc;          ///< psi_dc, its rate and acceleration (unwrapped), eq. (47)
  Derivative1 vartheta_c;      ///< vartheta_c and its rate, eq. (48)
  double beta = 0.0;           ///< the beta used in delta (beta_hat or atan2(v, u))
  double psi_tilde = 0.0;      ///< eq. (34), wrapped (rad)
  double cos_psi_tilde = 1.0;  ///< cos(psi_tilde)
  double sin_psi_tilde = 0.0;  ///< sin(psi_tilde)
  double delta = 0.0;          ///< eq. (24)
  double vartheta = 0.0;       ///< U delta y_e (robust: scaled)
  double r_d = 0.0;            ///< eq. (38) (rad/s)
  bool r_d_clamped = false;    ///< robust: |r_d| held at r_d_max
  double r_d_dot = 0.0;        ///< eq. (49) (rad/s^2)
  double r_tilde = 0.0;        ///< eq. (37) (rad/s)
  double u_d = 0.0;            ///< desired surge speed used (m/s): u_d, or reduced by turn_slowdown
  double u_tilde = 0.0;        ///< eq. (55) (m/s)
  double phi_r = 0.0;          ///< eq. (45)
  double phi_u = 0.0;          ///< eq. (61)
  Wrench command;              ///< eqs. (54), (67) (N, N m)
  Wrench delta_tau;            ///< sat(command) - command with ctx.limits, eq. (6)
  AftcUnitsStep units;         ///< the robust units' part
};

}  // namespace coxswain
