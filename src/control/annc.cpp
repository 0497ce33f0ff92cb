#include "coxswain/control/annc.hpp"

#include <cmath>
#include <cstring>

#include "coxswain/core/math.hpp"

namespace coxswain {
namespace {

/// Visitor that checks each number against its Range and names the first offender.
struct RangeChecker {
  void number(const char* key, double value, const Range& range, const char* unit, const char*) {
    if (!range.contains(value))
      throw std::invalid_argument(std::string("annc.") + key + " must be " + range.describe() +
                                  " (" + unit + "), got " + std::to_string(value));
  }
  void flag(const char*, bool, const char*) {}
};

}  // namespace

AnncController::NetworkPass AnncController::network_pass(const State& x, double z_u, double z2,
                                                         double h, State& next) {
  const AnncParams& p = params_;
  NetworkPass out;
  // One pass over the nodes, two to an instruction (GCC/Clang vector types): the sums W^T S and
  // |W|^2 in four partial sums each (node i into lane i mod 4; the last node, 124, added to the
  // totals), added pairwise at the end, the same terms as one running sum in another order
  // (results differ from it by rounding only) as independent chains, not one chain of 125
  // dependent additions; and the forward-Euler steps (A12)-(A13),
  // W + h (gamma S z - sigma W) = (1 - h sigma) W + (h gamma z) S.
  using Pair = double __attribute__((vector_size(16)));
  const auto load = [](const double* a) {
    Pair v;
    std::memcpy(&v, a, sizeof v);
    return v;
  };
  const auto store = [](double* a, Pair v) { std::memcpy(a, &v, sizeof v); };
  const double keep_u = 1.0 - h * p.sigma_u, keep_r = 1.0 - h * p.sigma_r;
  const double drive_u = h * p.gamma_u * z_u, drive_r = h * p.gamma_r * z2;
  constexpr std::size_t kNodes = AnncRbfBasis::kNodes;
  Pair su[2] = {}, sr[2] = {}, nu[2] = {}, nr[2] = {};
  std::size_t i = 0;
  for (; i + 4 <= kNodes; i += 4)
    for (std::size_t l = 0; l < 2; ++l) {
      const std::size_t k = i + 2 * l;
      const Pair wu = load(&x.W_u[k]), wr = load(&x.W_r[k]), si = load(&s_[k]);
      su[l] += wu * si;
      sr[l] += wr * si;
      nu[l] += wu * wu;
      nr[l] += wr * wr;
      store(&next.W_u[k], keep_u * wu + drive_u * si);  // (A12)
      store(&next.W_r[k], keep_r * wr + drive_r * si);  // (A13)
    }
  const auto total = [](const Pair* a) { return (a[0][0] + a[0][1]) + (a[1][0] + a[1][1]); };
  out.u = total(su);
  out.r = total(sr);
  out.norm2_u = total(nu);
  out.norm2_r = total(nr);
  for (; i < kNodes; ++i) {
    const double wu = x.W_u[i], wr = x.W_r[i], si = s_[i];
    out.u += wu * si;
    out.r += wr * si;
    out.norm2_u += wu * wu;
    out.norm2_r += wr * wr;
    next.W_u[i] = keep_u * wu + drive_u * si;  // (A12)
    next.W_r[i] = keep_r * wr + drive_r * si;  // (A13)
  }
  // Every stepped weight is finite when this bound is: the weights held are (a step is kept only
  // then), 0 <= S <= 1 (exp(-x^2) products of evaluate(); a NaN S makes nn and so the command
  // NaN, which the guard in update() catches), gamma, sigma >= 0 and h sigma <= 1 (validated), so
  // |(1 - h sigma) W + h gamma z S| <= |W| (1 - h sigma) + h gamma |z| <= norm(W) + h gamma |z|;
  // gamma |z| bounded too (and sigma norm(W), a check kept from when the step formed sigma W).
  // Conservative: it also refuses steps that a test per weight would keep, but only where these
  // pass 1e300 or the norm overflows (weights beyond 1e154), far outside any envelope
  // (docs/reliability.md).
  constexpr double kFinite = 1e300;  // far below the overflow at 1.8e308, rounding included
  const auto bounded = [&](double norm2, double gamma, double z, double sigma) {
    const double norm_w = std::sqrt(norm2), drive = gamma * std::abs(z);
    return norm_w + h * drive < kFinite && drive < kFinite && sigma * norm_w < kFinite;
  };
  out.weights_finite = bounded(out.norm2_u, p.gamma_u, z_u, p.sigma_u) &&
                       bounded(out.norm2_r, p.gamma_r, z2, p.sigma_r);
  return out;
}

AnncController::NetworkPass AnncController::frozen_network(const State& x, State& next) {
  NetworkPass out;  // nn = 0 (ablation use_nn: false); the weights stay as they are
  for (std::size_t i = 0; i < AnncRbfBasis::kNodes; ++i) {
    out.norm2_u += x.W_u[i] * x.W_u[i];
    out.norm2_r += x.W_r[i] * x.W_r[i];
  }
  next.W_u = x.W_u;
  next.W_r = x.W_r;
  out.weights_finite = true;
  return out;
}

void AnncParams::validate() const {
  RangeChecker check;
  AnncParams copy = *this;
  visit_params(check, copy);
}

AnncRbfBasis::AnncRbfBasis(double u_span, double v_span, double r_span, double width)
    : span_{u_span, v_span, r_span} {
  for (std::size_t d = 0; d < 3; ++d) {
    const double spacing = 2.0 * span_[d] / static_cast<double>(kPerAxis - 1);
    inv_width_[d] = 1.0 / (width * spacing);
    for (std::size_t i = 0; i < kPerAxis; ++i)
      centre_[d][i] = -span_[d] + 2.0 * span_[d] * static_cast<double>(i) / (kPerAxis - 1);
  }
}

std::array<double, 3> AnncRbfBasis::centre(std::size_t n) const {
  const std::size_t idx[3] = {n / (kPerAxis * kPerAxis), (n / kPerAxis) % kPerAxis, n % kPerAxis};
  std::array<double, 3> c{};
  for (std::size_t d = 0; d < 3; ++d) c[d] = centre_[d][idx[d]];
  return c;
}

void AnncRbfBasis::evaluate(double u, double v, double r, Vector& s) const {
  // (A9): S_n(X) = exp(-sum_d ((X_d - c_n,d) / b_d)^2) = prod_d g_d(i_d), (A10).
  const double x[3] = {u, v, r};
  double g[3][kPerAxis];
  for (std::size_t d = 0; d < 3; ++d)
    for (std::size_t i = 0; i < kPerAxis; ++i)
      g[d][i] = std::exp(-square((x[d] - centre_[d][i]) * inv_width_[d]));
  for (std::size_t i = 0; i < kPerAxis; ++i)
    for (std::size_t j = 0; j < kPerAxis; ++j) {
      const double gij = g[0][i] * g[1][j];
      for (std::size_t k = 0; k < kPerAxis; ++k) s[index(i, j, k)] = gij * g[2][k];
    }
}

AnncController::AnncController(ControllerContext ctx, AnncParams params)
    : Controller(std::move(ctx)),
      params_(params),
      basis_(params.rbf_u_span, params.rbf_v_span, params.rbf_r_span, params.rbf_width),
      psi_filter_(params.T_psi),
      r_filter_(params.T_r),
      // The LINEAR auxiliary systems: k_zeta0 = 0, eps irrelevant then.
      aux_u_(AuxiliaryParams{params.k_zeta_u1, 0.0, 1.0}),
      aux_r_(AuxiliaryParams{params.k_zeta_r1, 0.0, 1.0}),
      speed_(ctx_.path, ctx_.route, ctx_.u_d, ctx_.speed, ctx_.nominal, ctx_.limits) {
  params_.validate();
  const double h = ctx_.control_period;
  if (!(h > 0.0) || !std::isfinite(h))
    throw std::invalid_argument("annc: control_period must be a number > 0");
  // Forward Euler of the first-order filters (A5), (A7) is a convex combination, hence free of
  // overshoot, only for h <= T.
  if (params_.T_psi < h) throw std::invalid_argument("annc.T_psi must be >= the control period");
  if (params_.T_r < h) throw std::invalid_argument("annc.T_r must be >= the control period");
  // The leakage bound (A18) and the auxiliary decay (A19) hold in discrete time for
  // h * rate <= 1.
  if (h * params_.sigma_u > 1.0 || h * params_.sigma_r > 1.0)
    throw std::invalid_argument("annc.sigma_u and annc.sigma_r must be <= 1 / control period");
  if (h * params_.k_zeta_u1 > 1.0 || h * params_.k_zeta_r1 > 1.0)
    throw std::invalid_argument("annc.k_zeta_u1 and annc.k_zeta_r1 must be <= 1 / control period");
  declare_signals(
      {"psi_dc", "beta_hat", "r_d", "zeta_u", "zeta_r", "W_u_norm", "W_r_norm", "nn_u", "nn_r"});
}

void AnncController::reset(const Measurement& m) {
  states_[0] = states_[1] = State{};
  current_ = 0;
  aux_u_.reset(0.0);
  aux_r_.reset(0.0);
  psi_filter_.reset(0.0);
  r_filter_.reset(0.0);
  fault_ = false;
  for (double* s = signals(); s != signals() + kSignalCount; ++s) *s = 0.0;
  if (!(std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.psi))) return;
  State& x = states_[0];
  x.theta = initial_theta(ctx_.path, m.x, m.y);
  // Filters start at their inputs, so that no boundary-layer error (and no derivative kick)
  // exists at t = 0: psi_dc(0) = psi_d(0), alpha_f(0) = alpha_r(0) with psi_dc_dot(0) = 0.
  const PathFrame f = path_frame(ctx_.path, x.theta, m.x, m.y);
  const double psi_d =
      wrap_to_pi(leaky_alos_law(f.gamma_p, f.y_e, params_.lookahead, 0.0, 0.0, 0.0).psi_d);  // (A1)
  psi_filter_.reset(psi_d);
  r_filter_.reset(-params_.k_psi * wrap_to_pi(m.psi - psi_d));  // (A6) with psi_dc_dot = 0
}

Wrench AnncController::update(const Measurement& m) {
  if (reject_nonfinite(m)) return safe_command();
  const AnncParams& p = params_;
  const VesselParams& mp = ctx_.nominal;
  const double h = ctx_.control_period;
  const State& x = states_[current_];

  // ---- Outputs from the current states -------------------------------------------------------
  // Guidance: ALOS (A1) with the path variable of eq. (19).
  const PathFrame f = path_frame(ctx_.path, x.theta, m.x, m.y);
  const double U = std::hypot(m.u, m.v);
  const LeakyAlosOutput law =
      leaky_alos_law(f.gamma_p, f.y_e, p.lookahead, U, p.sigma_beta, x.beta_hat);  // (A1)-(A2)
  const double psi_d = wrap_to_pi(law.psi_d);
  // (A5): T_psi psi_dc_dot = psi_d - psi_dc, psi_d unwrapped next to psi_dc (errata on eq. (47)).
  const double psi_in = unwrap_near(psi_d, psi_filter_.state());
  const Derivative1 psi_dc = psi_filter_.output(psi_in);

  // Heading surface and virtual yaw rate, (A4), (A6).
  const double z1 = wrap_to_pi(m.psi - psi_d);
  const double alpha_r = -p.k_psi * z1 + psi_dc.d1;
  // DSC filter (A7): r_d = alpha_f, r_d_dot = (alpha_r - alpha_f) / T_r.
  const Derivative1 rd = r_filter_.output(alpha_r);
  const double z2 = m.r - rd.value;  // (A8)
  // u_d along the path at the path variable (constant off waypoint paths, then u_d' = 0).
  const double theta_dot = path_variable_rate(f, U, m.psi, p.k_s);  // eq. (19)
  const SpeedCommand sp = speed_.at(x.theta);
  const double u_d_dot = sp.du_ds * theta_dot;  // theta is arc length on a waypoint path
  const double z_u = m.u - sp.u_d;              // (A11)

  // RBF networks (A9)-(A13): nn = W^T S(X) at X = (u, v, r) from the current weights, their
  // norms (signals) and the weights' forward-Euler step into the other state buffer, made current
  // below only if all is finite. (network_pass(): the sums in four partial sums).
  basis_.evaluate(m.u, m.v, m.r, s_);
  State& next = states_[current_ ^ 1];
  const NetworkPass nn = p.use_nn ? network_pass(x, z_u, z2, h, next) : frozen_network(x, next);

  // ---- Commands (A14)-(A15) ---------------------------------------------------------------------
  const NominalAccel fa = nominal_accel(mp, m.u, m.v, m.r);  // eq. (5), nominal model only
  const double zeta_u = aux_u_.value(), zeta_r = aux_r_.value();
  Wrench cmd;
  cmd.tau_r = -p.k_r * z2 - z1 + mp.m33 * rd.d1 - mp.m33 * fa.f_r - nn.r +
              mp.m33 * p.k_zeta_r * zeta_r;                                          // (A14)
  cmd.tau_u = -p.k_u * z_u - mp.m11 * fa.f_u - nn.u + mp.m11 * p.k_zeta_u * zeta_u;  // (A15)
  if (u_d_dot != 0.0) cmd.tau_u += mp.m11 * u_d_dot;  // (A15) with u_d' (docs/paths.md)

  // Delta_tau = sat(tau_c) - tau_c, eq. (6) and errata, with the controller's own limits.
  const Wrench applied = ctx_.achievable(cmd);

  // ---- Advance every state by one forward-Euler step (into the other buffer and copies of the
  // filters, committed below) ----------------------------------------------------------------
  next.theta = x.theta + h * theta_dot;  // eq. (19)
  next.beta_hat = x.beta_hat;
  if (p.adaptive_sideslip) {
    const double b = x.beta_hat + h * p.k_beta * law.drive;  // (A2)
    next.beta_hat = clamp(b, -p.beta_max, p.beta_max);       // projection, (A3)
  }
  FirstOrderDerivativeFilter psi_next = psi_filter_, r_next = r_filter_;
  psi_next.advance(psi_in, h);  // (A5)
  psi_next.set_state(wrap_to_pi(psi_next.state()));
  r_next.advance(alpha_r, h);  // (A7)
  FiniteTimeAuxiliary aux_u_next = aux_u_, aux_r_next = aux_r_;
  if (p.use_auxiliary) {
    aux_u_next.advance(applied.tau_u - cmd.tau_u, h);  // (A16)
    aux_r_next.advance(applied.tau_r - cmd.tau_r, h);  // (A17)
  }

  // Guard: a finite but absurd measurement (e.g. 1e200 m/s) can overflow the law; then keep the
  // states, raise the fault flag and return the safe command.
  const bool finite = std::isfinite(cmd.tau_u) && std::isfinite(cmd.tau_r) &&
                      std::isfinite(next.theta) && std::isfinite(next.beta_hat) &&
                      std::isfinite(psi_next.state()) && std::isfinite(r_next.state()) &&
                      std::isfinite(aux_u_next.value()) && std::isfinite(aux_r_next.value()) &&
                      nn.weights_finite;
  if (!finite) {
    fault_ = true;
    return safe_command();
  }

  guidance_ = {x.theta, f.x_e, f.y_e, psi_d, speed_.leg_at(x.theta), sp.u_d};
  double* sig = signals();
  sig[kPsiDc] = psi_dc.value;
  sig[kBetaHat] = x.beta_hat;
  sig[kRd] = rd.value;
  sig[kZetaU] = zeta_u;
  sig[kZetaR] = zeta_r;
  sig[kWuNorm] = std::sqrt(nn.norm2_u);
  sig[kWrNorm] = std::sqrt(nn.norm2_r);
  sig[kNnU] = nn.u;
  sig[kNnR] = nn.r;
  current_ ^= 1;
  psi_filter_ = psi_next;
  r_filter_ = r_next;
  aux_u_ = aux_u_next;
  aux_r_ = aux_r_next;
  return cmd;
}

}  // namespace coxswain
