#include "coxswain/guidance/ialos.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "coxswain/core/math.hpp"
#include "coxswain/core/params.hpp"
#include "coxswain/vessel/steady_state.hpp"

namespace coxswain {
Ialos::Ialos(Path path, IalosParams p) : path_(std::move(path)), p_(p) {
  require_positive(p_.Delta, "Delta");
  require_positive(p_.k_beta, "k_beta");
  require_positive(p_.k_s, "k_s");
  if (!(p_.beta_max >= 0.0) || !std::isfinite(p_.beta_max))
    throw std::invalid_argument("beta_hat_max must be a finite number >= 0");
  if (!(p_.sideslip_filter_time >= 0.0) || !std::isfinite(p_.sideslip_filter_time))
    throw std::invalid_argument("sideslip_filter_time must be a finite number >= 0");
  if (!(p_.sideslip_preview_time >= 0.0) || !std::isfinite(p_.sideslip_preview_time))
    throw std::invalid_argument("sideslip_preview_time must be a finite number >= 0");
  tan_beta_max_ = std::tan(p_.beta_max > 0.0 ? p_.beta_max : 1.0);
  sway_extra_ = p_.sway_terms.extra_damping();
}

void Ialos::reset(double theta0, double beta_hat0, double psi_reference) {
  s_ = {theta0, beta_hat0, psi_reference, 0.0, false, {}};
}

IalosOutput Ialos::evaluate(const Measurement& m, double side_force) const {
  IalosOutput o;
  o.theta = s_.theta;
  o.beta_hat = s_.beta_hat;
  const PathFrame f = path_frame(path_, s_.theta, m.x, m.y);  // eqs. (7)-(10)
  o.gamma_p = f.gamma_p;
  o.x_e = f.x_e;
  o.y_e = f.y_e;
  o.U = norm2(m.u, m.v);

  // eq. (17), errata: psi_d = gamma_p - atan(y_e / Delta + beta_hat). Robust profile: minus the
  // measured sideslip as well (or the nominal model's on the path, model_sideslip), so that the
  // course (not the heading) points along the LOS vector and beta_hat is left with the part no
  // measurement shows (a current); clamped like beta_hat.
  if (p_.compensate_sideslip) {
    const double u = std::max(std::abs(m.u), p_.speed_floor);
    if (p_.model_sideslip) {  // the steady turn's sway on the path's curvature
      // The curvature a preview time ahead (at the speed U): the low pass below delays the
      // compensation by about its time constant, and the preview takes that back on a path
      // whose curvature changes (a sine, a corner's ends).
      const double ahead = p_.sideslip_preview_time * o.U / f.path_speed;
      const double kappa =
          ahead > 0.0 ? curvature_at(path_, s_.theta + ahead) : f.dgamma_dtheta / f.path_speed;
      const double v_max = u * tan_beta_max_;
      o.steady_sway = s_.steady_sway;
      const double v = steady_turn_sway_near(p_.sway_params, p_.sway_terms, u, kappa, v_max,
                                             side_force, o.steady_sway, sway_extra_);
      o.beta_m_raw = u > 0.0 ? std::atan(v / u) : 0.0;
    } else {
      const double bm = std::atan(m.v / u);
      o.beta_m_raw = p_.beta_max > 0.0 ? clamp(bm, -p_.beta_max, p_.beta_max) : bm;
    }
    // Low-passed, the compensation removes the steady sideslip (a turn's, a current's) but not
    // the sway transient of the heading loop itself: on a hull whose sway answers the yaw rate
    // quickly (the Otter) the raw beta_m closes a fast loop psi -> v -> psi_d (docs/equations.md).
    const bool filtered = p_.sideslip_filter_time > 0.0 && s_.beta_m_started;
    o.beta_m = filtered ? s_.beta_m_filtered : o.beta_m_raw;
  }
  const double psi_d = f.gamma_p - o.beta_m - std::atan(f.y_e / p_.Delta + s_.beta_hat);
  o.psi_d = wrap_to_pi(psi_d);
  o.psi_d_unwrapped = unwrap_near(psi_d, s_.psi_d_unwrapped);

  // eq. (19); gamma_p' = d gamma_p / d theta * theta'.
  o.theta_dot = path_variable_rate(f, o.U, m.psi, p_.k_s);
  o.gamma_p_dot = f.dgamma_dtheta * o.theta_dot;

  // eq. (18). hypot avoids overflow for huge y_e; U Delta (y_e / norm) keeps the product finite.
  o.los_norm = norm2(p_.Delta, f.y_e + p_.Delta * s_.beta_hat);
  const double ratio = f.y_e / o.los_norm;
  o.beta_hat_dot = p_.k_beta * (o.U * p_.Delta * ratio - s_.beta_hat);
  return o;
}

void Ialos::advance(const IalosOutput& out, double h, bool freeze_beta) {
  s_.theta += h * out.theta_dot;                          // eq. (19), forward Euler
  if (!freeze_beta) s_.beta_hat += h * out.beta_hat_dot;  // eq. (18), forward Euler
  if (p_.beta_max > 0.0) s_.beta_hat = clamp(s_.beta_hat, -p_.beta_max, p_.beta_max);
  s_.psi_d_unwrapped = out.psi_d_unwrapped;
  s_.steady_sway = out.steady_sway;
  if (p_.sideslip_filter_time > 0.0) {  // first-order low pass, exact for a held input
    if (!s_.beta_m_started) {
      s_.beta_m_filtered = out.beta_m_raw;
      s_.beta_m_started = true;
    } else {
      if (h != filter_h_) {  // the period is fixed in a run: exp() once, not every period
        filter_h_ = h;
        filter_a_ = 1.0 - std::exp(-h / p_.sideslip_filter_time);
      }
      s_.beta_m_filtered += filter_a_ * (out.beta_m_raw - s_.beta_m_filtered);
    }
  }
}

}  // namespace coxswain
