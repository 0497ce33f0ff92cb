#include "coxswain/control/aftc/law.hpp"

#include <cmath>
#include <stdexcept>

#include "coxswain/control/aftc/units.hpp"
#include "coxswain/core/math.hpp"

namespace coxswain {
namespace {

AuxiliaryParams aux_params(double k1, double k0, double eps, bool finite_time) {
  return {k1, finite_time ? k0 : 0.0, eps};  // ablation: linear system drops the k_zeta0 term
}

}  // namespace

AftcLaw::AftcLaw(const ControllerContext& ctx, const AftcLawConfig& c)
    : ctx_(ctx),
      c_(c),
      los_(c.guidance_law == AftcGuidanceLaw::los),
      ialos_(ctx.path, IalosParams{c.Delta, c.k_beta, c.k_s, c.beta_hat_max}),
      td3_(c.td3),
      td2_(c.td2),
      psi_filter_(c.filter_time_constant),
      vartheta_filter_(c.filter_time_constant),
      fcdo_(ctx.nominal, c.fcdo),
      theta_r_(SingleParameterParams{c.c_r, c.sigma_r}),
      theta_u_(SingleParameterParams{c.c_u, c.sigma_u}),
      zeta_r_(aux_params(c.k_zeta_r1, c.k_zeta_r0, c.eps_r, c.finite_time_aux)),
      zeta_u_(aux_params(c.k_zeta_u1, c.k_zeta_u0, c.eps_u, c.finite_time_aux)),
      speed_(ctx.path, ctx.route, ctx.u_d, ctx.speed, ctx.nominal, ctx.limits) {
  const double h = ctx.control_period;
  if (!(h > 0.0) || !std::isfinite(h))
    throw std::invalid_argument("control_period must be a finite number > 0");
  if (c_.differentiator == Differentiator::td) {
    if (!TrackingDifferentiator3::euler_stable(c_.td3, h))
      throw std::invalid_argument(
          "iota1: the TD of eq. (47) is unstable under forward Euler at "
          "this control period (repeated pole: need iota1 * h < 2)");
    if (!TrackingDifferentiator2::euler_stable(c_.td2, h))
      throw std::invalid_argument(
          "iota2: the TD of eq. (48) is unstable under forward Euler at "
          "this control period (repeated pole: need iota2 * h < 2)");
  } else if (!(c_.filter_time_constant >= h)) {
    throw std::invalid_argument("filter_time_constant must be >= control_period");
  }
  if (c_.use_fcdo) Fcdo::check_period(c_.fcdo, h);
  if (!FiniteTimeAuxiliary::euler_stable(zeta_r_.params(), h))
    throw std::invalid_argument(
        "k_zeta_r1, k_zeta_r0, eps_r: need h (k_zeta_r1 + 1.5 k_zeta_r0 / sqrt(eps_r)) < 2");
  if (!FiniteTimeAuxiliary::euler_stable(zeta_u_.params(), h))
    throw std::invalid_argument(
        "k_zeta_u1, k_zeta_u0, eps_u: need h (k_zeta_u1 + 1.5 k_zeta_u0 / sqrt(eps_u)) < 2");
  if (!(h * c_.sigma_r <= 1.0)) throw std::invalid_argument("sigma_r must be <= 1 / h");
  if (!(h * c_.sigma_u <= 1.0)) throw std::invalid_argument("sigma_u must be <= 1 / h");
}

Wrench AftcLaw::holding_force(const Measurement& m) const {
  const BodyForce hold = fcdo_.coriolis_damping(m.u, m.v, m.r);
  return ctx_.achievable(Wrench{hold.u, hold.r});
}

template <class Units>
void AftcLaw::front_end(const Measurement& m, const Units& units, AftcStep& st,
                        bool observing) const {
  if (observing) {  // eq. (29)
    if (c_.use_fcdo)
      fcdo_.estimate(m.u, m.v, m.r, st.fcdo);
    else
      st.fcdo = FcdoEstimate{};
  }

  // eqs. (7)-(19), psi_d less the units' heading correction (0: eq. (17) as printed).
  const PathFrame frame = ialos_.frame(m);
  const double beta_m = units.heading_offset(m, frame, ialos_.state().theta,
                                             observing ? &st.fcdo : nullptr, st.units);
  ialos_.evaluate(m, frame, beta_m, st.guidance);
  const IalosOutput& g = st.guidance;

  // eq. (34) with the raw psi_d; the TD supplies only its derivatives (docs/equations.md).
  st.psi_tilde = wrap_to_pi(m.psi - g.psi_d);
  st.cos_psi_tilde = std::cos(st.psi_tilde);
  st.sin_psi_tilde = std::sin(st.psi_tilde);

  // eq. (24): delta with beta replaced (errata): beta = beta_hat (beta_tilde = 0) or the
  // measured atan2(v, u). sin(x)/x and (1 - cos x)/x by their series near 0.
  const double Delta = c_.Delta;
  st.beta = c_.beta_source == BetaSource::measured ? std::atan2(m.v, m.u) : g.beta_hat;
  const double beta_tilde = st.beta - g.beta_hat;
  st.delta = (one_minus_cos_over_x(st.psi_tilde, st.cos_psi_tilde) * (g.y_e - Delta * beta_tilde) +
              sinc(st.psi_tilde, st.sin_psi_tilde) *
                  (Delta + g.y_e * st.beta + Delta * g.beta_hat * st.beta)) /
             g.los_norm;
  st.vartheta = units.cross_term(g.U * st.delta * g.y_e, g.y_e);  // input of the TD (48)
}

template <class Units>
void AftcLaw::reset(const Measurement& m0, Units& units, AftcStep& st) {
  const double beta_hat0 = los_ ? 0.0 : c_.beta_hat0;
  ialos_.reset(initial_theta(ctx_.path, m0.x, m0.y), beta_hat0, m0.psi);
  units.reset(holding_force(m0));
  front_end(m0, units, st, false);  // no side force yet: the observer is reset below
  const IalosOutput& g = st.guidance;
  ialos_.reset(g.theta, beta_hat0, g.psi_d_unwrapped);
  td3_.reset(g.psi_d_unwrapped);  // at rest on the first psi_d
  psi_filter_.reset(g.psi_d_unwrapped);
  td2_.reset(st.vartheta);  // at rest on the first vartheta
  vartheta_filter_.reset(st.vartheta);
  fcdo_.reset(m0.u, m0.v, m0.r);  // p_hat = M nu: p_tilde = 0
  theta_r_.reset(c_.use_nn ? c_.Theta_r_hat0 : 0.0);
  theta_u_.reset(c_.use_nn ? c_.Theta_u_hat0 : 0.0);
  zeta_r_.reset(0.0);
  zeta_u_.reset(0.0);
}

template <class Units>
void AftcLaw::update(const Measurement& m, Units& units, AftcStep& st) {
  const double h = ctx_.control_period;
  const VesselParams& M = ctx_.nominal;
  const AftcLawConfig& p = c_;

  front_end(m, units, st, true);
  const IalosOutput& g = st.guidance;

  // Derivatives of psi_d and vartheta: TDs (47)-(48) or the first-order ablation.
  if (p.differentiator == Differentiator::td) {
    st.psi_dc = td3_.output();
    st.vartheta_c = td2_.output();
  } else {
    st.psi_dc = psi_filter_.output(g.psi_d_unwrapped);
    st.vartheta_c = vartheta_filter_.output(st.vartheta);
  }
  // d_hat and psi_dc'' as the laws use them: through the noise filter when on (the FCDO's own
  // step below keeps its unfiltered estimate).
  BodyForce d_hat = st.fcdo.d_hat;
  double psi_dc_ddot = st.psi_dc.d2;
  units.smooth_noise(d_hat, psi_dc_ddot);
  const double psi_dc_dot = st.psi_dc.d1;
  const double vartheta_c_dot = st.vartheta_c.d1;

  // ---- yaw, eqs. (37)-(38), (45), (49), (54)
  st.r_d = -p.k_psi * st.psi_tilde + psi_dc_dot - st.vartheta;  // eq. (38), psi_d' -> psi_dc'
  // eq. (49) corrected (errata: k_psi, not k_2)
  st.r_d_dot = -p.k_psi * (m.r - psi_dc_dot) + psi_dc_ddot - vartheta_c_dot;
  st.r_d_clamped = false;
  units.bound_virtual_rate(st.r_d, st.r_d_dot, st.r_d_clamped);
  st.r_tilde = m.r - st.r_d;                               // eq. (37)
  const NominalAccel f = nominal_accel(M, m.u, m.v, m.r);  // eq. (5), nominal
  st.phi_r = phi_yaw(m.u, m.v, m.r);                       // eq. (45)
  const double nn_r =
      p.use_nn ? M.m33 * (units.nn_gain_r(theta_r_.gain(st.phi_r)) * st.r_tilde) : 0.0;
  // eq. (54), errata: m33 * vartheta_c' (not theta_c'); m33 r_d' expands to
  // -m33 k_psi (r - psi_dc') + m33 psi_dc'' - m33 vartheta_c'. The cross term -c psi_tilde with
  // the paper's c = 1 unless heading_cross_weight says otherwise (docs/equations.md).
  const double tau_rc = -p.k_r * st.r_tilde + M.m33 * st.r_d_dot - d_hat.r - M.m33 * f.f_r - nn_r -
                        p.heading_cross_weight * st.psi_tilde +
                        M.m33 * p.k_zeta_r * zeta_r_.value();

  // ---- surge, eqs. (55), (61), (67); u_d' = 0 for a constant u_d (errata), else the speed
  // profile's (docs/paths.md): m11 u_d' enters eq. (67) from the derivative of eq. (55).
  const SpeedCommand sp = speed_.at(g.theta);
  double u_d = sp.u_d;
  double u_d_dot = sp.du_ds * g.theta_dot;  // theta is arc length on a waypoint path
  units.shape_speed(u_d, u_d_dot, st.cos_psi_tilde, st.sin_psi_tilde, m.r - psi_dc_dot);
  st.u_d = u_d;
  st.u_tilde = m.u - u_d;               // eq. (55)
  st.phi_u = phi_surge(m.u, m.v, m.r);  // eq. (61)
  const double nn_u =
      p.use_nn ? M.m11 * (units.nn_gain_u(theta_u_.gain(st.phi_u)) * st.u_tilde) : 0.0;
  const double tau_uc = -p.k_u * st.u_tilde - M.m11 * f.f_u - d_hat.u - nn_u +
                        M.m11 * p.k_zeta_u * zeta_u_.value() +
                        (u_d_dot != 0.0 ? M.m11 * u_d_dot : 0.0);  // eq. (67) with u_d'

  st.command = {tau_uc, tau_rc};
  units.smooth_command(st.command);
  const Wrench applied = ctx_.achievable(st.command);  // eq. (6), own limits (or set)
  st.delta_tau = {applied.tau_u - st.command.tau_u, applied.tau_r - st.command.tau_r};

  // ---- every state advanced by forward Euler
  if (p.differentiator == Differentiator::td) {
    td3_.advance(g.psi_d_unwrapped, h);  // eq. (47)
    td2_.advance(st.vartheta, h);        // eq. (48)
  } else {
    psi_filter_.advance(g.psi_d_unwrapped, h);
    vartheta_filter_.advance(st.vartheta, h);
  }
  if (p.use_fcdo)  // eq. (28) with the applied tau (errata), or the force the units say acts
    fcdo_.advance(m.u, m.v, m.r, units.observed_force(applied), h, st.fcdo);
  const bool sat_r = st.delta_tau.tau_r != 0.0, sat_u = st.delta_tau.tau_u != 0.0;
  if (p.use_nn) {
    theta_r_.advance(st.phi_r, st.r_tilde, h, units.adapts(sat_r));  // eq. (51)
    theta_u_.advance(st.phi_u, st.u_tilde, h, units.adapts(sat_u));  // eq. (64), errata: u_tilde^2
    units.project(theta_r_, theta_u_);
  }
  zeta_r_.advance(st.delta_tau.tau_r, h);  // eqs. (52)-(53)
  zeta_u_.advance(st.delta_tau.tau_u, h);  // eqs. (65)-(66)
  // eqs. (18)-(19); law los: IALOS with beta_hat frozen at 0 (docs/guidance.md, "AFTC").
  const bool freeze = units.freeze_beta(g.y_e, sat_r, st.r_d_clamped, h);
  ialos_.advance(g, h, los_ || freeze);
  units.advance(st);
}

template void AftcLaw::reset(const Measurement&, NoUnits&, AftcStep&);
template void AftcLaw::reset(const Measurement&, AftcUnits&, AftcStep&);
template void AftcLaw::update(const Measurement&, NoUnits&, AftcStep&);
template void AftcLaw::update(const Measurement&, AftcUnits&, AftcStep&);

}  // namespace coxswain
