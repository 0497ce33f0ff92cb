#pragma once
// The robust units wired to the hooks of AFTC's law (control/aftc/law.hpp). NoUnits is the law as
// printed: every hook the identity, compiled away. AftcUnits holds one of each unit, each off
// unless its configuration switches it on; a hook asks only the units that act there.
#include "coxswain/control/aftc/actuator_lag.hpp"
#include "coxswain/control/aftc/beta_windup_guard.hpp"
#include "coxswain/control/aftc/command_filter.hpp"
#include "coxswain/control/aftc/course_to_heading.hpp"
#include "coxswain/control/aftc/network_bounds.hpp"
#include "coxswain/control/aftc/noise_filter.hpp"
#include "coxswain/control/aftc/params.hpp"
#include "coxswain/control/aftc/scaled_cross_term.hpp"
#include "coxswain/control/aftc/side_force_channel.hpp"
#include "coxswain/control/aftc/step.hpp"
#include "coxswain/control/aftc/turn_slowdown.hpp"
#include "coxswain/control/aftc/virtual_rate_bound.hpp"
#include "coxswain/core/math.hpp"

namespace coxswain {

/// The paper's law: no unit.
struct NoUnits {
  /// No heading correction: psi_d of eq. (17).
  double heading_offset(const Measurement&, const PathFrame&, double, const FcdoEstimate*,
                        AftcUnitsStep&) const {
    return 0.0;
  }
  /// vartheta = U delta y_e of eq. (38), unscaled.
  double cross_term(double vartheta, double) const { return vartheta; }
  /// r_d and its rate of eqs. (38), (49), unbounded.
  void bound_virtual_rate(double&, double&, bool&) const {}
  /// The yaw network's loop gain c_r Theta_r_hat phi_r^2 of eq. (54) (1/s), unbounded.
  double nn_gain_r(double g) const { return g; }
  /// The surge network's loop gain c_u Theta_u_hat phi_u^2 of eq. (67) (1/s), unbounded.
  double nn_gain_u(double g) const { return g; }
  /// u_d and its rate as the speed profile gives them (eq. 55).
  void shape_speed(double&, double&, double, double, double) const {}
  /// d_hat and psi_dc'' of eqs. (49), (54), (67) as the FCDO and TD3 give them.
  void smooth_noise(BodyForce&, double&) const {}
  /// The command of eqs. (54), (67) unfiltered.
  void smooth_command(Wrench&) const {}
  /// The FCDO sees the applied command (eq. 28).
  Wrench observed_force(const Wrench& applied) const { return applied; }
  /// Eqs. (51), (64) run in every period.
  bool adapts(bool) const { return true; }
  /// No projection of Theta_r_hat, Theta_u_hat.
  void project(SingleParameterEstimator&, SingleParameterEstimator&) const {}
  /// Eq. (18) runs in every period.
  bool freeze_beta(double, bool, bool, double) const { return false; }
  /// No state to advance.
  void advance(const AftcStep&) const {}
  /// No state to reset.
  void reset(const Wrench&) const {}
};

/// Every robust unit, composed at compile time (no virtual call): the wiring of the diagram in
/// control/aftc.hpp. The network bounds, the turn slowdown, the virtual rate bound and the scaled
/// cross term are functions of the period: no state, so nothing to save, check or reset.
class AftcUnits {
 public:
  /// Each unit of the resolved c, on or off as c says; ctx must outlive the units.
  AftcUnits(const AftcConfig& c, const ControllerContext& ctx)
      : course_(c.course_to_heading, ctx, c.law.beta_hat_max),
        side_force_(c.side_force, ctx,
                    c.course_to_heading.mode == CourseToHeading::Mode::model && c.law.use_fcdo,
                    c.course_to_heading.filter_time),
        lag_(c.actuator_lag, ctx.control_period, c.law.use_fcdo),
        guard_(c.beta_windup_guard, c.law.Delta),
        network_(c.network_bounds),
        slowdown_(c.turn_slowdown),
        rate_(c.virtual_rate_bound),
        cross_(c.scaled_cross_term),
        filter_(c.command_filter, ctx.control_period),
        noise_(c.noise_filter, ctx.control_period),
        on_{course_.on(), side_force_.on(), lag_.on(),    guard_.on(), slowdown_.on(),
            rate_.on(),   cross_.on(),      filter_.on(), noise_.on()} {}

  /// Any unit on: the law runs with these hooks; else as printed (NoUnits).
  bool any() const {
    return on_.course || on_.side_force || on_.lag || on_.guard || network_.on() || on_.slowdown ||
           on_.rate || on_.cross || on_.filter || on_.noise;
  }

  // The hooks of the law.
  /// The course-to-heading correction beta_m, under the side force of the FCDO's estimate e
  /// (nullptr: none yet, at reset).
  double heading_offset(const Measurement& m, const PathFrame& f, double theta,
                        const FcdoEstimate* e, AftcUnitsStep& out) const {
    if (on_.course && e && on_.side_force) {
      // The yaw moment acting: the last applied one, or with the actuator lag the one produced.
      const double yaw = on_.lag ? lag_.produced().tau_r : side_force_.yaw_moment();
      side_force_.side_force(m, *e, yaw, course_.filtered(), out.side_force_estimate,
                             out.side_force);
    } else {
      out.side_force_estimate = out.side_force = 0.0;
    }
    if (!on_.course) return out.beta_m = 0.0;
    return out.beta_m = course_.offset(m, f, theta, out.side_force, out.course);
  }
  /// vartheta of eq. (38), scaled by the cross-track error y_e (m) with the scaled cross term.
  double cross_term(double vartheta, double y_e) const {
    return on_.cross ? cross_.scale(vartheta, y_e) : vartheta;
  }
  /// r_d (rad/s) and r_d_dot (rad/s^2) of eqs. (38), (49) held within the virtual rate bound;
  /// `clamped` set when |r_d| was held.
  void bound_virtual_rate(double& r_d, double& r_d_dot, bool& clamped) const {
    if (on_.rate) rate_.bound(r_d, r_d_dot, clamped);
  }
  /// The yaw network's loop gain g = c_r Theta_r_hat phi_r^2 of eq. (54) (1/s), bounded.
  double nn_gain_r(double g) const { return network_.gain_r(g); }
  /// The surge network's loop gain g = c_u Theta_u_hat phi_u^2 of eq. (67) (1/s), bounded.
  double nn_gain_u(double g) const { return network_.gain_u(g); }
  /// u_d (m/s) and u_d_dot (m/s^2) of eq. (55) reduced in a turn (TurnSlowdown), for the cosine
  /// and sine of psi_tilde and its rate e_rate = r - psi_dc_dot (rad/s).
  void shape_speed(double& u_d, double& u_d_dot, double cos_e, double sin_e, double e_rate) const {
    if (on_.slowdown) slowdown_.shape(u_d, u_d_dot, cos_e, sin_e, e_rate);
  }
  /// d_hat (N, N, N m) and psi_dc'' (rad/s^2) of eqs. (49), (54), (67) through the noise
  /// filter when on.
  void smooth_noise(BodyForce& d_hat, double& psi_dc_ddot) {
    if (on_.noise) noise_.smooth(d_hat, psi_dc_ddot);
  }
  /// The command of eqs. (54), (67) through the command filter when on.
  void smooth_command(Wrench& cmd) {
    if (on_.filter) filter_.smooth(cmd);
  }
  /// The force eq. (28) integrates for the applied command: through the actuator lag when on.
  Wrench observed_force(const Wrench& applied) {
    return on_.lag ? lag_.observed(applied) : applied;
  }
  /// False when eq. (51) or (64) is only to leak this period (`saturated`: its input at its
  /// limit).
  bool adapts(bool saturated) const { return network_.grows(saturated); }
  /// Theta_r_hat and Theta_u_hat projected onto their bounds (NetworkBounds).
  void project(SingleParameterEstimator& theta_r, SingleParameterEstimator& theta_u) const {
    network_.project(theta_r, theta_u);
  }
  /// True when eq. (18) is to hold beta_hat this period of length h (s) (BetaWindupGuard).
  bool freeze_beta(double y_e, bool yaw_saturated, bool r_d_clamped, double h) {
    return on_.guard && guard_.freeze(y_e, yaw_saturated, r_d_clamped, h);
  }
  /// The units' own states stepped over the period of the update `st`.
  void advance(const AftcStep& st) {
    if (on_.course) course_.advance(st.units.course);
    if (on_.side_force)
      side_force_.advance(st.units.side_force_estimate, st.command.tau_r + st.delta_tau.tau_r);
  }
  /// Every state at its start; the actuator lag at rest on `produced`.
  void reset(const Wrench& produced) {
    course_.reset();
    side_force_.reset();
    lag_.reset(produced);
    guard_.reset();
    filter_.reset(produced);
    noise_.reset();
  }

  /// The states of the units that are on (the others keep theirs: off, nothing moves them).
  void save(AftcUnitsState& s) const {
    if (on_.course) s.course_to_heading = course_.state();
    if (on_.side_force) side_force_.save(s.side_force);
    if (on_.lag) s.actuator_lag = lag_.state();
    if (on_.guard) s.beta_windup_guard = guard_.state();
    if (on_.filter) s.command_filter = filter_.state();
    if (on_.noise) s.noise_filter = noise_.state();
  }
  /// The states of the units that are on set from s (the inverse of save()).
  void restore(const AftcUnitsState& s) {
    if (on_.course) course_.set_state(s.course_to_heading);
    if (on_.side_force) side_force_.set_state(s.side_force);
    if (on_.lag) lag_.set_state(s.actuator_lag);
    if (on_.guard) guard_.set_state(s.beta_windup_guard);
    if (on_.filter) filter_.set_state(s.command_filter);
    if (on_.noise) noise_.set_state(s.noise_filter);
  }
  /// True when the states of the units that are on are finite. The course-to-heading
  /// correction's and the guard's off keep their reset values (0), so one sum covers them.
  bool finite() const {
    const CourseToHeading::State& c = course_.state();
    return all_finite(c.filtered, c.guess.v, guard_.state().settled_time) &&
           (!on_.lag || lag_.finite()) && (!on_.side_force || side_force_.finite()) &&
           (!on_.filter || filter_.finite()) && (!on_.noise || noise_.finite());
  }
  /// Every state, whether on or not (reset, state()).
  void save_all(AftcUnitsState& s) const {
    s.course_to_heading = course_.state();
    side_force_.save(s.side_force);
    s.actuator_lag = lag_.state();
    s.beta_windup_guard = guard_.state();
    s.command_filter = filter_.state();
    s.noise_filter = noise_.state();
  }

  /// The course-to-heading correction.
  const CourseToHeading& course_to_heading() const { return course_; }
  /// The side-force channel.
  const SideForceChannel& side_force() const { return side_force_; }
  /// The actuator lag.
  const ActuatorLag& actuator_lag() const { return lag_; }
  /// The windup guard of beta_hat.
  const BetaWindupGuard& beta_windup_guard() const { return guard_; }
  /// The command filter.
  const CommandFilter& command_filter() const { return filter_; }
  /// The noise filter.
  const NoiseFilter& noise_filter() const { return noise_; }

 private:
  CourseToHeading course_;
  SideForceChannel side_force_;
  ActuatorLag lag_;
  BetaWindupGuard guard_;
  NetworkBounds network_;
  TurnSlowdown slowdown_;
  VirtualRateBound rate_;
  ScaledCrossTerm cross_;
  CommandFilter filter_;
  NoiseFilter noise_;
  // Which units act, read once from their configurations (a flag each, not a test of a gain, in
  // every hook).
  struct On {
    bool course, side_force, lag, guard, slowdown, rate, cross, filter, noise;
  } on_;
};

}  // namespace coxswain
