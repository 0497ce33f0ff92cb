// Gains from the vessel: the rules that turn AFTC's `auto` values into numbers (docs/equations.md,
// "Gains from the vessel"). The paper profile resolves them to the Sec. 6.1.1 values; the robust
// profile derives them from what the controller knows (nominal model, limits, u_d, h).
#include <algorithm>
#include <cmath>

#include "coxswain/control/aftc.hpp"
#include "coxswain/path/path.hpp"
#include "coxswain/vessel/steady_state.hpp"

namespace coxswain {
namespace {

/// Sets x to `value` when it is auto.
void rule(double& x, double value) {
  if (is_auto(x)) x = value;
}

/// "auto" becomes "on" in the robust profile and "off" in the paper profile.
void rule(std::string& s, bool robust) {
  if (s == "auto") s = robust ? "on" : "off";
  if (s == "true") s = "on";
  if (s == "false") s = "off";
}

/// Half the range of an actuator: the magnitude available in both directions for symmetric
/// limits, and a fair size for asymmetric ones.
double half_range(double lo, double hi) {
  return 0.5 * (hi - lo);
}

/// The yaw rate of the nominal model's steady turn at surge speed u whose sideslip is beta:
/// tan(beta) d22 / m11 from eq. (4)'s sway balance for a diagonal model (exactly), else the
/// curvature found by bisection on steady_turn_sway() (steady_state.hpp) times U.
double yaw_rate_at_sideslip(const VesselParams& M, const ManeuveringTerms& t, double u,
                            double beta) {
  if (t.diagonal()) return std::tan(beta) * M.d22 / M.m11;
  const double v_target = u * std::tan(beta);
  const auto sway = [&](double kappa) {
    return std::abs(steady_turn_sway(M, t, u, kappa, 2.0 * v_target, 0.0, 60));
  };
  double lo = 0.0, hi = std::tan(beta) * M.d22 / (M.m11 * u);  // the diagonal model's curvature
  for (int i = 0; i < 60 && sway(hi) < v_target; ++i) hi *= 2.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (sway(mid) < v_target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * std::hypot(u, v_target);
}

void paper_values(AftcParams& p) {  // Sec. 6.1.1 and docs/equations.md's choices
  rule(p.k_beta, 6.0);
  rule(p.Delta, 10.0);
  rule(p.k_psi, 12.0);
  rule(p.k_r, 10.0);
  rule(p.k_u, 25.0);
  rule(p.td3.iota, 20.0);
  rule(p.td2.iota, 20.0);
  for (double& d : p.fcdo.D1) rule(d, 10.0);
  rule(p.fcdo.d_bar[0], 20.0);
  rule(p.fcdo.d_bar[1], 5.0);
  rule(p.fcdo.d_bar[2], 7.0);
  rule(p.fcdo.boundary_layer, 0.0);
  for (double* x :
       {&p.beta_hat_max, &p.beta_settle_time, &p.sideslip_filter_time, &p.sideslip_preview_time,
        &p.side_force_filter_time, &p.side_force_frequency_time, &p.cross_term_length, &p.r_d_max,
        &p.Theta_r_max, &p.Theta_u_max, &p.nn_gain_max_r, &p.nn_gain_max_u, &p.turn_slowdown,
        &p.actuator_lag})
    rule(*x, 0.0);
}

void robust_values(AftcParams& p, const ControllerContext& ctx) {
  const VesselParams& M = ctx.nominal;
  const double h = ctx.control_period, u_d = std::max(ctx.u_d, 1e-3);
  const double tau_u = half_range(ctx.limits.tau_u_min, ctx.limits.tau_u_max);
  const double tau_r = half_range(ctx.limits.tau_r_min, ctx.limits.tau_r_max);
  // A length when the vessel has none: 4 sqrt(m33 / m11) is the length of a slender hull whose
  // yaw inertia is m L^2 / 16 (paper-usv: 2.5 m, CyberShip II: 1.3 m against its 1.255 m).
  const double L = ctx.vessel_length > 0.0 ? ctx.vessel_length : 4.0 * std::sqrt(M.m33 / M.m11);

  // Guidance: a look-ahead of a few lengths, and at least four yaw time constants of travel,
  // so that the heading loop is faster than the geometry it follows (Fossen 2021, ch. 12:
  // Delta of 1.5-2.5 L for LOS steering is the usual range). The lengths yield to the path's
  // smallest radius (a look-ahead beyond it aims across the bend); the yaw time constants do not
  // (below them the heading loop cannot follow; path_fit_warnings() says so).
  // A course that first turns the wrong way (course_response()): the guidance's rate u_d / Delta
  // a third of its right-half-plane zero z (a loop around such a zero needs its crossover well
  // below z, Skogestad & Postlethwaite 2005, sec. 5.6, z / 2 at most; a third chosen from the
  // battery, docs/field.md), and the sideslip it compensates taken from the model on the path's
  // curvature, since the measured one carries the wrong-way answer straight back into psi_d
  // (docs/equations.md, "Wrong-way course").
  const CourseResponse course = course_response(M, ctx.nominal_terms, u_d);
  const double Delta_course = course.zero > 0.0 ? 3.0 * u_d / course.zero : 0.0;
  if (course.zero > 0.0 && p.sideslip_compensation == "auto") p.sideslip_compensation = "model";
  rule(p.Delta, std::max({std::min(2.5 * L, smallest_radius(ctx.path)), 4.0 * u_d * M.m33 / M.d33,
                          Delta_course}));
  const double Delta = p.Delta;
  // k_beta: eq. (18) drives beta_hat towards U Delta y_e / norm (m^2/s, not rad); scaled by
  // 1 / (4 Delta^2) it is an integral LOS with the rate U y_e / (4 Delta norm) (Borhaug 2008's
  // form), whose leakage k_beta is negligible.
  rule(p.k_beta, 1.0 / (4.0 * Delta * Delta));
  rule(p.beta_hat_max, 0.5);  // Assumption 3's small beta: 0.5 rad (29 deg)
  rule(p.cross_term_length, Delta);
  // Three guidance time constants Delta / u_d of settling before eq. (18) learns (aftc.cpp).
  rule(p.beta_settle_time, 3.0 * Delta / u_d);
  // The measured sideslip low-passed with its corner at 10 u_d / Delta, about the yaw-rate loop's
  // bandwidth: sideslip changing at the guidance's pace is compensated, the heading loop's own
  // fast sway is not fed back into psi_d (docs/equations.md, "Sideslip filter").
  // With the model's compensation (where the course turns the wrong way first) 0.2 Delta / u_d,
  // 0.6 / z with the Delta above: the compensation, which the FCDO's side force enters, then
  // changes no faster than the zero allows; no slower, since a first-order low pass behind a
  // preview flattens the turn's sideslip by T_beta^2 / 2 beta'' beyond the delay the preview
  // takes back (docs/equations.md, "Wrong-way course", (4)).
  const bool model = p.sideslip_compensation == "model";
  rule(p.sideslip_filter_time, (model ? 0.2 : 0.1) * Delta / u_d);
  // The model's compensation read ahead by the filter's time constant, which takes back the low
  // pass's delay, plus 0.15 Delta / u_d (0.45 / z), the zero's lead (docs/equations.md, (5)).
  rule(p.sideslip_preview_time, model ? p.sideslip_filter_time + 0.15 * Delta / u_d : 0.0);

  // Yaw: heading bandwidth k_psi = 3 u_d / Delta (three times the guidance's own rate u_d / Delta),
  // the yaw-rate loop three times faster again (omega_r = k_r / m33 = 3 k_psi), surge at k_psi.
  rule(p.k_psi, 3.0 * u_d / Delta);
  rule(p.k_r, 3.0 * p.k_psi * M.m33);
  rule(p.k_u, p.k_psi * M.m11);
  // The FCDO's side force through its own critically damped low pass, with T_beta's lag on it
  // taken back (docs/equations.md, "Side-force filter"): as fast as the heading loop allows. With
  // the observer cancelling the dynamics, psi_tilde obeys m33 s^2 + (k_r + m33 k_psi) s +
  // (c + k_r k_psi) = 0 (eqs. 37-38, 54): natural frequency omega_h; tau = 2.5 / omega_h passes
  // 14 % at omega_h (the side force carries the heading loop's motion through the model's
  // deviation; faster, it closes a limit cycle there: 2.5 chosen from the battery, docs/field.md).
  const double omega_h = std::sqrt((p.heading_cross_weight + p.k_r * p.k_psi) / M.m33);  // rad/s
  rule(p.side_force_filter_time, model ? 2.5 / omega_h : 0.0);
  // The filtered side force shaped for its own frequency (docs/equations.md, "Side-force
  // shaping"), that frequency averaged over 1 / z, about the time the zero takes to act:
  // a sinusoid's estimate needs no longer (it does not ripple), a transient's is forgotten then.
  rule(p.side_force_frequency_time,
       model && p.side_force_filter_time > 0.0 && course.zero > 0.0 ? 1.0 / course.zero : 0.0);
  // r_d within what the vessel can turn at: the steady yaw rate of 80 % of the yaw moment, the
  // rate of a turn of radius L / 2 at u_d, and the rate whose steady sideslip is 0.5 rad (m11 r /
  // d22 from the sway balance m11 u r + d22 v = 0 of eq. 4; the general model's own steady turn).
  rule(p.r_d_max, std::min({0.8 * tau_r / M.d33, 2.0 * u_d / L,
                            yaw_rate_at_sideslip(M, ctx.nominal_terms, u_d, 0.5)}));

  // Networks: their loop gains c Theta_hat phi^2 add to omega_r = k_r / m33 (yaw) and
  // omega_u = k_u / m11 (surge). Forward Euler of e' = -(omega + g) e stays monotone for
  // h (omega + g + k_psi) < 1; the bound also keeps g no larger than the designed gain omega.
  const double w_r = p.k_r / M.m33, w_u = p.k_u / M.m11;
  rule(p.nn_gain_max_r, std::max(0.0, std::min(w_r, 1.0 / h - w_r - p.k_psi)));
  rule(p.nn_gain_max_u, std::max(0.0, std::min(w_u, 1.0 / h - w_u)));
  // Theta_hat itself bounded where the gain bound is reached at phi = 1.
  rule(p.Theta_r_max, p.nn_gain_max_r / p.c_r);
  rule(p.Theta_u_max, p.nn_gain_max_u / p.c_u);
  rule(p.turn_slowdown, 0.5);  // half of u_d heading the wrong way (docs/equations.md)
  // The actuators' own lag where the vessel declares one (the Otter's shaft speeds): eq. (28)
  // then sees the force produced, not the one commanded (docs/equations.md, "Actuator lag").
  rule(p.actuator_lag, ctx.thrusters ? ctx.thrusters->time_constant : 0.0);

  // Filters scale with h: the paper's values at h = 0.01 s (iota h = 0.2, D1 h = 0.1).
  rule(p.td3.iota, std::min(20.0, 0.2 / h));
  rule(p.td2.iota, std::min(20.0, 0.2 / h));
  for (double& d : p.fcdo.D1) rule(d, std::min(10.0, 0.1 / h));
  // d_bar: 5 % of each actuator's range (the sway axis has none: 5 % of surge's).
  rule(p.fcdo.d_bar[0], 0.05 * tau_u);
  rule(p.fcdo.d_bar[1], 0.05 * tau_u);
  rule(p.fcdo.d_bar[2], 0.05 * tau_r);
  // Boundary layer: the linear inner gain D1 + d_bar / bl at h (D1 + d_bar / bl) = 0.5, half of
  // the bound Fcdo::check_period enforces, for the largest axis.
  double bl = 0.0;
  for (int i = 0; i < 3; ++i)
    bl = std::max(bl, h * p.fcdo.d_bar[i] / std::max(0.5 - h * p.fcdo.D1[i], 0.1));
  rule(p.fcdo.boundary_layer, bl > 0.0 ? bl : 1.0);
}

}  // namespace

AftcParams resolve_aftc_params(const AftcParams& in, const ControllerContext& ctx) {
  AftcParams p = in;
  const bool robust = p.profile != "paper";
  if (robust)
    robust_values(p, ctx);
  else
    paper_values(p);
  for (std::string* s : {&p.beta_windup_guard, &p.sideslip_compensation, &p.conditional_adaptation,
                         &p.fcdo_power_layer})
    rule(*s, robust);
  // On in the robust profile (it acts only where the shaping does: a course with a zero); it
  // answers the full CyberShip II's last sine cases (docs/equations.md, "Side-force shaping").
  rule(p.shaping_turn_zero, robust);
  // The power layer's slope: 0.4 / h, so that with D1 h = 0.1 and the boundary layer's 0.4 the
  // observer's inner linear gain stays at h k = 0.9 < 1.
  p.fcdo.power_layer_slope = switch_on(p.fcdo_power_layer) ? 0.4 / ctx.control_period : 0.0;
  return p;
}

CourseResponse course_response(const VesselParams& M, const ManeuveringTerms& t, double u) {
  CourseResponse c;
  c.wrong_way = (M.m11 * u + t.d23) / (M.m22 * u);
  if (c.wrong_way > 1.0) c.zero = M.d22 / M.m22 / (c.wrong_way - 1.0);
  return c;
}

AftcParams AftcParams::paper() {
  AftcParams p;
  p.profile = "paper";
  return resolve_aftc_params(p, ControllerContext{});
}

}  // namespace coxswain
