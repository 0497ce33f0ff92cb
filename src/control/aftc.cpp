#include "coxswain/control/aftc.hpp"

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

#include "coxswain/core/math.hpp"

namespace coxswain {
namespace {

// Side-force shaping: the level the tone rides on averaged over this many frequency windows
// (docs/equations.md, "Side-force shaping").
constexpr double kLevelTimes = 3.0;

AftcParams validated(AftcParams p) {
  validate(p);
  return p;
}

bool finite(double x) {
  return std::isfinite(x);
}

bool finite(const AftcState& s) {
  return finite(s.guidance.theta) && finite(s.guidance.beta_hat) &&
         finite(s.guidance.psi_d_unwrapped) && finite(s.td3.v1) && finite(s.td3.v2) &&
         finite(s.td3.v3) && finite(s.td2.v4) && finite(s.td2.v5) && finite(s.psi_filter.x1) &&
         finite(s.psi_filter.x2) && finite(s.vartheta_filter) && finite(s.fcdo.p_u) &&
         finite(s.fcdo.p_v) && finite(s.fcdo.p_r) && finite(s.Theta_r_hat) &&
         finite(s.Theta_u_hat) && finite(s.zeta_r) && finite(s.zeta_u) &&
         finite(s.side_force_filter.y1) && finite(s.side_force_filter.y2) &&
         finite(s.side_force_frequency.level.y1) && finite(s.side_force_frequency.level.y2) &&
         finite(s.side_force_frequency.prefilter.y1) &&
         finite(s.side_force_frequency.prefilter.y2) && finite(s.side_force_frequency.power[0]) &&
         finite(s.side_force_frequency.power[1]) && finite(s.side_force_frequency.curvature[0]) &&
         finite(s.side_force_frequency.curvature[1]) && finite(s.produced.tau_u) &&
         finite(s.produced.tau_r);
}

IalosParams ialos_params(const AftcParams& p, const ControllerContext& ctx) {
  const bool model = p.sideslip_compensation == "model";
  return {p.Delta,
          p.k_beta,
          p.k_s,
          p.beta_hat_max,
          switch_on(p.sideslip_compensation) || model,
          0.5 * ctx.u_d,
          p.sideslip_filter_time,
          model,
          p.sideslip_preview_time,
          ctx.nominal,
          ctx.nominal_terms};
}

AuxiliaryParams aux_params(double k1, double k0, double eps, bool finite_time) {
  return {k1, finite_time ? k0 : 0.0, eps};  // ablation: linear system drops the k_zeta0 term
}

}  // namespace

void validate(const AftcParams& p) {
  AftcParams copy = p;
  check_ranges(copy);
  if (!(p.td3.a3 * p.td3.a2 > p.td3.a1))
    throw std::invalid_argument("a1, a2, a3 must satisfy a3 * a2 > a1 (TD of eq. (47) Hurwitz)");
}

AftcController::AftcController(ControllerContext ctx, AftcParams params)
    : Controller(std::move(ctx)),
      params_(validated(resolve_aftc_params(validated(std::move(params)), ctx_))),
      beta_source_(params_.beta_source == "measured" ? BetaSource::measured : BetaSource::estimate),
      differentiator_(params_.differentiator == "first_order" ? Differentiator::first_order
                                                              : Differentiator::td),
      ialos_(ctx_.path, ialos_params(params_, ctx_)),
      td3_(params_.td3),
      td2_(params_.td2),
      psi_filter_(params_.filter_time_constant),
      vartheta_filter_(params_.filter_time_constant),
      fcdo_(ctx_.nominal, params_.fcdo),
      side_force_filter_(params_.side_force_filter_time > 0.0 ? params_.side_force_filter_time
                                                              : 1.0),
      theta_r_(SingleParameterParams{params_.c_r, params_.sigma_r, params_.Theta_r_max,
                                     params_.nn_gain_max_r,
                                     switch_on(params_.conditional_adaptation)}),
      theta_u_(SingleParameterParams{params_.c_u, params_.sigma_u, params_.Theta_u_max,
                                     params_.nn_gain_max_u,
                                     switch_on(params_.conditional_adaptation)}),
      zeta_r_(
          aux_params(params_.k_zeta_r1, params_.k_zeta_r0, params_.eps_r, params_.finite_time_aux)),
      zeta_u_(
          aux_params(params_.k_zeta_u1, params_.k_zeta_u0, params_.eps_u, params_.finite_time_aux)),
      speed_(ctx_.path, ctx_.route, ctx_.u_d, ctx_.speed, ctx_.nominal, ctx_.limits) {
  const double h = ctx_.control_period;
  if (!(h > 0.0) || !std::isfinite(h))
    throw std::invalid_argument("control_period must be a finite number > 0");
  if (differentiator_ == Differentiator::td) {
    if (!TrackingDifferentiator3::euler_stable(params_.td3, h))
      throw std::invalid_argument(
          "iota1: the TD of eq. (47) is unstable under forward Euler at "
          "this control period (repeated pole: need iota1 * h < 2)");
    if (!TrackingDifferentiator2::euler_stable(params_.td2, h))
      throw std::invalid_argument(
          "iota2: the TD of eq. (48) is unstable under forward Euler at "
          "this control period (repeated pole: need iota2 * h < 2)");
  } else if (!(params_.filter_time_constant >= h)) {
    throw std::invalid_argument("filter_time_constant must be >= control_period");
  }
  if (params_.use_fcdo) Fcdo::check_period(params_.fcdo, h);
  if (!FiniteTimeAuxiliary::euler_stable(zeta_r_.params(), h))
    throw std::invalid_argument(
        "k_zeta_r1, k_zeta_r0, eps_r: need h (k_zeta_r1 + 1.5 k_zeta_r0 / sqrt(eps_r)) < 2");
  if (!FiniteTimeAuxiliary::euler_stable(zeta_u_.params(), h))
    throw std::invalid_argument(
        "k_zeta_u1, k_zeta_u0, eps_u: need h (k_zeta_u1 + 1.5 k_zeta_u0 / sqrt(eps_u)) < 2");
  if (!(h * params_.sigma_r <= 1.0)) throw std::invalid_argument("sigma_r must be <= 1 / h");
  if (!(h * params_.sigma_u <= 1.0)) throw std::invalid_argument("sigma_u must be <= 1 / h");
  beta_guard_ = switch_on(params_.beta_windup_guard);
  model_sideslip_ = params_.sideslip_compensation == "model" && params_.use_fcdo;
  side_force_filtered_ = model_sideslip_ && params_.side_force_filter_time > 0.0;
  nominal_extra_ = ctx_.nominal_terms.extra_damping();
  if (params_.actuator_lag > 0.0 && params_.use_fcdo)
    lag_factor_ = 1.0 - std::exp(-h / params_.actuator_lag);
  if (side_force_filtered_ && params_.side_force_frequency_time > 0.0) {
    // Side-force shaping (side_force_shaping.hpp): the zero at the speed the rules are for; the
    // estimator's low pass at 3 z (the heading loop's own motion, several times faster, kept out
    // of the estimate; a sinusoid's frequency is that of any linear filter's output).
    const double tau = params_.side_force_filter_time;
    const double zero = course_response(ctx_.nominal, ctx_.nominal_terms, ctx_.u_d).zero;
    shaping_ = side_force_shaping(zero, tau, params_.sideslip_filter_time);
    const double prefilter = zero > 0.0 ? 1.0 / (3.0 * zero) : tau;
    side_force_frequency_.emplace(prefilter, params_.side_force_frequency_time,
                                  kLevelTimes * params_.side_force_frequency_time);
    turn_zero_ = switch_on(params_.shaping_turn_zero) && zero > 0.0;
  }
  los_ = params_.guidance_law == "los";
  if (!los_ && params_.guidance_law != "ialos")
    throw std::invalid_argument("guidance_law must be ialos or los");
  declare_signals({"psi_dc", "beta_hat", "d_u_hat", "d_v_hat", "d_r_hat", "Theta_u_hat",
                   "Theta_r_hat", "zeta_u", "zeta_r", "r_d", "psi_tilde", "r_tilde", "u_tilde",
                   "vartheta_c", "delta"});
  collect(steps_[current_].state);
}

void AftcController::collect(AftcState& s) const {
  s.guidance = ialos_.state();
  s.td3 = td3_.state();
  s.td2 = td2_.state();
  s.psi_filter = psi_filter_.state();
  s.vartheta_filter = vartheta_filter_.state();
  s.fcdo = fcdo_.state();
  s.Theta_r_hat = theta_r_.value();
  s.Theta_u_hat = theta_u_.value();
  s.zeta_r = zeta_r_.value();
  s.zeta_u = zeta_u_.value();
  s.side_force_filter = side_force_filter_.state();
  if (side_force_frequency_) s.side_force_frequency = side_force_frequency_->state();
  s.produced = produced_;
}

void AftcController::restore(const AftcState& s) {
  ialos_.set_state(s.guidance);
  td3_.set_state(s.td3);
  td2_.set_state(s.td2);
  psi_filter_.set_state(s.psi_filter);
  vartheta_filter_.set_state(s.vartheta_filter);
  fcdo_.set_state(s.fcdo);
  theta_r_.set_state(s.Theta_r_hat);
  theta_u_.set_state(s.Theta_u_hat);
  zeta_r_.set_state(s.zeta_r);
  zeta_u_.set_state(s.zeta_u);
  side_force_filter_.set_state(s.side_force_filter);
  if (side_force_frequency_) side_force_frequency_->set_state(s.side_force_frequency);
  produced_ = s.produced;
}

void AftcController::front_end(const Measurement& m, AftcStep& st, bool observe_side_force) const {
  st.fcdo = params_.use_fcdo ? fcdo_.estimate(m.u, m.v, m.r) : FcdoEstimate{};  // eq. (29)
  st.side_force_estimate = observe_side_force ? external_side_force(m, st.fcdo) : 0.0;
  st.side_force = st.side_force_estimate;
  // Robust, side-force filter: y1 + T_beta y1' of 1 / (tau s + 1)^2, whose T_beta y1' cancels the
  // sideslip filter 1 / (T_beta s + 1) that the compensation goes through next (ialos.cpp), to
  // first order in the side force: it reaches psi_d through 1 / (tau s + 1)^2 alone. Before the
  // filter's first step (the first update) the estimate itself, as if at rest on it. With the
  // side-force shaping the part of y1 above its level is shaped for the frequency estimated in it
  // instead (side_force_shaping.hpp; docs/equations.md, "Side-force shaping").
  if (side_force_filtered_ && observe_side_force && side_force_filter_.state().started) {
    const double y1 = side_force_filter_.value(), y1_rate = side_force_filter_.rate();
    const double T_beta = params_.sideslip_filter_time;
    if (side_force_frequency_) {
      // The level m (a steady force) compensated as it is, the rest shaped for its frequency.
      const FrequencyEstimator& e = *side_force_frequency_;
      const double m_level = e.level(), m_rate = e.level_rate();
      // Robust, shaping_turn_zero: z = d22 / (m22 (rho - 1)) of the linear sway row with d22
      // replaced by the sway damping linearized at the compensated turn's sway, d/dv of the
      // v-only terms (d22 + d22_v |v| + d22_vv v^2) v (maneuvering_model.hpp; the turn's
      // d22_r |r| and d23_v |v| r are left out: 0.091 against 0.10 rad/s at kappa 0.05 on the
      // full CyberShip II, docs/equations.md), v = u beta_m with the low-passed
      // compensation's sideslip (tan beta ~ beta: within 4 % at 0.35 rad; the low-passed one, as
      // the last period's root would close a loop from the side force through the zero back into
      // it within a period): the nonlinear damping moves the zero from 0.022 to 0.07 rad/s in the
      // sine's turns at 0.15 m/s (docs/equations.md, "Side-force shaping").
      const SideForceShaping* sh = &shaping_;
      SideForceShaping at_turn;
      if (turn_zero_) {
        const double v = std::abs(m.u * ialos_.state().beta_m_filtered);
        const ManeuveringTerms& t = ctx_.nominal_terms;
        const double d22 = ctx_.nominal.d22;
        at_turn = shaping_;
        at_turn.inv_zero *= d22 / (d22 + (2.0 * t.d22_v + 3.0 * t.d22_vv * v) * v);
        sh = &at_turn;
      }
      st.side_force =
          shaped_side_force(y1 - m_level, y1_rate - m_rate, e.frequency_squared(), *sh) + m_level +
          T_beta * m_rate;
    } else {
      st.side_force = y1 + T_beta * y1_rate;
    }
  }
  const IalosOutput& g = st.guidance = ialos_.evaluate(m, st.side_force);

  // eq. (34) with the raw psi_d; the TD supplies only its derivatives (docs/equations.md).
  st.psi_tilde = wrap_to_pi(m.psi - g.psi_d);

  // eq. (24): delta with beta replaced (errata): beta = beta_hat (beta_tilde = 0) or the
  // measured atan2(v, u). sin(x)/x and (1 - cos x)/x by their series near 0.
  const double Delta = params_.Delta;
  st.beta = beta_source_ == BetaSource::measured ? std::atan2(m.v, m.u) : g.beta_hat;
  const double beta_tilde = st.beta - g.beta_hat;
  st.delta = (one_minus_cos_over_x(st.psi_tilde) * (g.y_e - Delta * beta_tilde) +
              sinc(st.psi_tilde) * (Delta + g.y_e * st.beta + Delta * g.beta_hat * st.beta)) /
             g.los_norm;
  st.vartheta = g.U * st.delta * g.y_e;  // input of the TD (48)
  // Robust profile, scaled cross term: the backstepping of eq. (38) on the guidance term
  // V1 = ln(1 + y_e^2 / Lambda^2) / 2 instead of y_e^2 / 2 divides the term by Lambda^2 + y_e^2:
  // in 1/s like k_psi, and bounded by U / (2 Lambda) however far the path is.
  const double Lambda = params_.cross_term_length;
  if (Lambda > 0.0) st.vartheta /= Lambda * Lambda + g.y_e * g.y_e;
}

double AftcController::external_side_force(const Measurement& m, const FcdoEstimate& e) const {
  if (!model_sideslip_) return 0.0;
  // The FCDO's lumped sway force d_v, eq. (29), holds what the diagonal nominal model leaves out
  // besides the external force b_v. The sway row of the full model, m22 v' + m23 r' = n_v + b_v,
  // against the observer's m22 v' = m22 f_v + d_v: b_v = d_v - (n_v - m22 f_v) + m23 r', with
  // n_v the nominal terms' sway row (sway_numerator()), f of the diagonal model, and r' the
  // observer's own yaw acceleration f_r + (tau_r + d_r) / m33 (tau_r the last applied moment).
  // Without m23 r' the yaw loop's fast motion would come back through the compensation into psi_d.
  const VesselParams& M = ctx_.nominal;
  const ManeuveringTerms& t = ctx_.nominal_terms;
  const NominalAccel diag = nominal_accel(M, m.u, m.v, m.r);
  const double n_v = sway_numerator(M, t, m.u, m.v, m.r, nominal_extra_);
  // The yaw moment acting: the applied one, or with the actuator lag the one produced by now.
  const double tau_r =
      lag_factor_ > 0.0 ? produced_.tau_r : last_step().command.tau_r + last_step().delta_tau.tau_r;
  const double r_dot = diag.f_r + (tau_r + e.d_hat.r) / M.m33;
  return e.d_hat.v - (n_v - M.m22 * diag.f_v) + t.m23 * r_dot;
}

void AftcController::reset(const Measurement& m) {
  fault_ = false;
  Measurement m0 = m;
  if (!(std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.psi) && std::isfinite(m.u) &&
        std::isfinite(m.v) && std::isfinite(m.r))) {
    fault_ = true;  // start from the origin at rest; the first finite update takes over
    m0 = Measurement{m.t, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  }
  const double beta_hat0 = los_ ? 0.0 : params_.beta_hat0;
  ialos_.reset(initial_theta(ctx_.path, m0.x, m0.y), beta_hat0, m0.psi);
  AftcStep st;
  front_end(m0, st, false);  // no side force yet: the observer is reset below
  ialos_.reset(st.guidance.theta, beta_hat0, st.guidance.psi_d_unwrapped);
  td3_.reset(st.guidance.psi_d_unwrapped);  // at rest on the first psi_d
  psi_filter_.reset(st.guidance.psi_d_unwrapped);
  td2_.reset(st.vartheta);  // at rest on the first vartheta
  vartheta_filter_.reset(st.vartheta);
  fcdo_.reset(m0.u, m0.v, m0.r);  // p_hat = M nu: p_tilde = 0
  theta_r_.reset(params_.use_nn ? params_.Theta_r_hat0 : 0.0);
  theta_u_.reset(params_.use_nn ? params_.Theta_u_hat0 : 0.0);
  zeta_r_.reset(0.0);
  zeta_u_.reset(0.0);
  side_force_filter_.set_state({});  // started by the first update's estimate
  if (side_force_frequency_) side_force_frequency_->set_state({});
  // The actuators start producing what holds the measured velocity (the nominal model's
  // C nu + D nu, within what they can produce): nothing at rest; at cruising speed its drag.
  const BodyForce hold = fcdo_.coriolis_damping(m0.u, m0.v, m0.r);
  produced_ = ctx_.achievable(Wrench{hold.u, hold.r});
  settled_time_ = 0.0;
  steps_[current_] = AftcStep{};
  collect(steps_[current_].state);
  guidance_ = {st.guidance.theta,
               st.guidance.x_e,
               st.guidance.y_e,
               st.guidance.psi_d,
               speed_.leg_at(st.guidance.theta),
               speed_.at(st.guidance.theta).u_d};
}

Wrench AftcController::update(const Measurement& m) {
  if (reject_nonfinite(m)) return safe_command();
  const double h = ctx_.control_period;
  const VesselParams& M = ctx_.nominal;
  const AftcParams& p = params_;

  // Written in the other buffer, which becomes last_step() only if the whole update is finite.
  AftcStep& st = steps_[current_ ^ 1];
  st = AftcStep{};
  collect(st.state);
  front_end(m, st);
  const IalosOutput& g = st.guidance;
  const BodyForce& d_hat = st.fcdo.d_hat;

  // Derivatives of psi_d and vartheta: TDs (47)-(48) or the first-order ablation.
  if (differentiator_ == Differentiator::td) {
    st.psi_dc = td3_.output();
    st.vartheta_c = td2_.output();
  } else {
    st.psi_dc = psi_filter_.output(g.psi_d_unwrapped);
    st.vartheta_c = vartheta_filter_.output(st.vartheta);
  }
  const double psi_dc_dot = st.psi_dc.d1, psi_dc_ddot = st.psi_dc.d2;
  const double vartheta_c_dot = st.vartheta_c.d1;

  // ---- yaw, eqs. (37)-(38), (45), (49), (54)
  st.r_d = -p.k_psi * st.psi_tilde + psi_dc_dot - st.vartheta;  // eq. (38), psi_d' -> psi_dc'
  // eq. (49) corrected (errata: k_psi, not k_2)
  st.r_d_dot = -p.k_psi * (m.r - psi_dc_dot) + psi_dc_ddot - vartheta_c_dot;
  // Robust profile: r_d within the vessel's turning ability; a clamped r_d is constant.
  if (p.r_d_max > 0.0 && std::abs(st.r_d) > p.r_d_max) {
    st.r_d = clamp(st.r_d, -p.r_d_max, p.r_d_max);
    st.r_d_dot = 0.0;
    st.r_d_clamped = true;
  }
  st.r_tilde = m.r - st.r_d;                               // eq. (37)
  const NominalAccel f = nominal_accel(M, m.u, m.v, m.r);  // eq. (5), nominal
  st.phi_r = phi_yaw(m.u, m.v, m.r);                       // eq. (45)
  const double nn_r = p.use_nn ? M.m33 * theta_r_.feedback(st.phi_r, st.r_tilde) : 0.0;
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
  // Robust profile, turn slowdown: u_d scaled by f = 1 - s (1 - cos psi_tilde) / 2 while the
  // heading is off, with f' = -s sin(psi_tilde) / 2 psi_tilde' (psi_tilde' = r - psi_dc').
  if (p.turn_slowdown > 0.0) {
    const double f_slow = 1.0 - 0.5 * p.turn_slowdown * (1.0 - std::cos(st.psi_tilde));
    const double f_dot = -0.5 * p.turn_slowdown * std::sin(st.psi_tilde) * (m.r - psi_dc_dot);
    u_d_dot = u_d_dot * f_slow + u_d * f_dot;
    u_d *= f_slow;
  }
  st.u_d = u_d;
  st.u_tilde = m.u - u_d;               // eq. (55)
  st.phi_u = phi_surge(m.u, m.v, m.r);  // eq. (61)
  const double nn_u = p.use_nn ? M.m11 * theta_u_.feedback(st.phi_u, st.u_tilde) : 0.0;
  const double tau_uc = -p.k_u * st.u_tilde - M.m11 * f.f_u - d_hat.u - nn_u +
                        M.m11 * p.k_zeta_u * zeta_u_.value() +
                        (u_d_dot != 0.0 ? M.m11 * u_d_dot : 0.0);  // eq. (67) with u_d'

  st.command = {tau_uc, tau_rc};
  const Wrench applied = ctx_.achievable(st.command);  // eq. (6), own limits (or set)
  st.delta_tau = {applied.tau_u - st.command.tau_u, applied.tau_r - st.command.tau_r};

  // ---- advance every state by forward Euler
  if (differentiator_ == Differentiator::td) {
    td3_.advance(g.psi_d_unwrapped, h);  // eq. (47)
    td2_.advance(st.vartheta, h);        // eq. (48)
  } else {
    psi_filter_.advance(g.psi_d_unwrapped, h);
    vartheta_filter_.advance(st.vartheta, h);
  }
  // Robust, actuator lag: eq. (28) with the force the actuators have produced by the period's
  // start, the applied command through their first-order lag (exact for a held command), instead
  // of the command itself; the observer then does not take the lag's shortfall for a disturbance
  // and hand it back to the command (docs/equations.md, "Actuator lag").
  Wrench tau_seen = applied;
  if (lag_factor_ > 0.0) {
    tau_seen = produced_;
    produced_.tau_u += lag_factor_ * (applied.tau_u - produced_.tau_u);
    produced_.tau_r += lag_factor_ * (applied.tau_r - produced_.tau_r);
  }
  if (p.use_fcdo)
    fcdo_.advance(m.u, m.v, m.r, tau_seen, h, st.fcdo);  // eq. (28), applied tau (errata)
  if (side_force_frequency_ && side_force_filter_.state().started)
    side_force_frequency_->advance(side_force_filter_.value(), h);  // of y1 before its step
  if (side_force_filtered_) side_force_filter_.advance(st.side_force_estimate, h);
  const bool sat_r = st.delta_tau.tau_r != 0.0, sat_u = st.delta_tau.tau_u != 0.0;
  if (p.use_nn) {
    theta_r_.advance(st.phi_r, st.r_tilde, h, sat_r);  // eq. (51)
    theta_u_.advance(st.phi_u, st.u_tilde, h, sat_u);  // eq. (64) corrected: u_tilde^2 (errata)
  }
  zeta_r_.advance(st.delta_tau.tau_r, h);  // eqs. (52)-(53)
  zeta_u_.advance(st.delta_tau.tau_u, h);  // eqs. (65)-(66)
  // eqs. (18)-(19); robust windup guard: no crab-angle learning while far from the path (the
  // LOS angle, not a crab angle, then explains the heading), while r_d is clamped or the yaw
  // moment saturates (the heading cannot follow psi_d), and for beta_settle_time after: the
  // approach y_e ~ y_0 exp(-U t / Delta) feeds eq. (18) with y_0 Delta in all, a crab angle of
  // y_0 / (4 Delta) that is not there; three time constants Delta / u_d leave 5 % of it.
  const bool guarded = std::abs(g.y_e) > p.Delta || sat_r || st.r_d_clamped;
  settled_time_ = guarded ? 0.0 : settled_time_ + h;
  // Law los: IALOS with beta_hat frozen at 0 (docs/guidance.md, "AFTC").
  ialos_.advance(g, h, los_ || (beta_guard_ && (guarded || settled_time_ < p.beta_settle_time)));

  collect(next_);
  if (!finite(next_) || !std::isfinite(tau_uc) || !std::isfinite(tau_rc)) {
    restore(st.state);  // an absurd (finite) measurement overflowed: keep the last good states
    fault_ = true;
    return safe_command();
  }
  current_ ^= 1;

  guidance_ = {g.theta, g.x_e, g.y_e, g.psi_d, speed_.leg_at(g.theta), st.u_d};
  double* sig = signals();
  sig[kPsiDc] = wrap_to_pi(st.psi_dc.value);  // wrapped like the psi_d column
  sig[kBetaHat] = g.beta_hat;
  sig[kDuHat] = d_hat.u;
  sig[kDvHat] = d_hat.v;
  sig[kDrHat] = d_hat.r;
  sig[kThetaUHat] = st.state.Theta_u_hat;
  sig[kThetaRHat] = st.state.Theta_r_hat;
  sig[kZetaU] = st.state.zeta_u;
  sig[kZetaR] = st.state.zeta_r;
  sig[kRd] = st.r_d;
  sig[kPsiTilde] = st.psi_tilde;
  sig[kRTilde] = st.r_tilde;
  sig[kUTilde] = st.u_tilde;
  sig[kVarthetaC] = st.vartheta_c.value;
  sig[kDelta] = st.delta;
  return st.command;
}

}  // namespace coxswain
