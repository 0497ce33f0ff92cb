#pragma once
// Side-force channel, robust AFTC (docs/equations.md, "Side-force channel"): the external sway
// force b_v that the FCDO's lumped estimate implies, for the model sideslip of the course-to-
// heading correction (course_to_heading.hpp). The sway row of the full model,
// m22 v' + m23 r' = n_v + b_v, against the observer's m22 v' = m22 f_v + d_v gives
//   b_v = d_v - (n_v - m22 f_v) + m23 r',   r' = f_r + (tau_r + d_r) / m33,
// n_v the nominal terms' sway row, f of the diagonal model, tau_r the yaw moment acting. Then:
//   filter   b through 1 / (tau s + 1)^2, taken as y1 + T_beta y1' (the sideslip filter's lag
//            taken back), so that the heading loop's fast motion in b does not reach psi_d;
//   shaping  the part of y1 above its level m (a second-order average over 3 T_w) shaped for the
//            frequency w estimated in it (the course's right-half-plane zero z inverted at w,
//            side_force_shaping.hpp), b_c = m + T_beta m' + shaped(y1 - m, y1' - m', w);
//   turn zero  z taken at the compensated turn's sway damping instead of at v = 0.
// Active with sideslip_compensation model and the FCDO on.
#include <optional>

#include "coxswain/control/aftc/rules.hpp"
#include "coxswain/control/side_force_shaping.hpp"
#include "coxswain/filter/frequency_estimator.hpp"
#include "coxswain/filter/second_order_low_pass.hpp"
#include "coxswain/observer/fcdo.hpp"
#include "coxswain/vessel/maneuvering_model.hpp"

namespace coxswain {

/// The side-force channel as a scenario writes it (controller.aftc.*).
struct SideForceChannelParams {
  double side_force_filter_time = kAuto;         ///< tau (s); 0 = unfiltered
  double side_force_frequency_time = kAuto;      ///< T_w (s); 0 = no shaping
  Switch shaping_turn_zero = Switch::automatic;  ///< the zero z taken at the compensated turn
};

/// The keys of the side-force channel.
template <class V>
void visit_params(V& v, SideForceChannelParams& p) {
  v.number("side_force_filter_time", p.side_force_filter_time, Range::nonnegative().or_auto(), "s",
           "robust, with sideslip_compensation model: the FCDO's side force reaches the "
           "compensation through a critically damped second-order low pass of this time constant "
           "instead of the sideslip filter's lag; auto = 2.5 / omega_h with model, omega_h = "
           "sqrt((heading_cross_weight + k_r k_psi) / m33) the heading loop's natural frequency, "
           "else 0; 0 = the side force straight into the sideslip filter");
  v.number("side_force_frequency_time", p.side_force_frequency_time, Range::nonnegative().or_auto(),
           "s",
           "robust, with side_force_filter_time > 0: the filtered side force, less its level (a "
           "second-order average over 3 times this, compensated whole), is shaped for the "
           "frequency estimated in it (gain and lead of the course's right-half-plane zero z at "
           "that frequency, the filters' lags taken back there), the estimate averaged over two "
           "cascaded windows of this time constant; auto = 1 / z where the course has such a "
           "zero and the measurements are exact, else 0; 0 = off");
  visit_switch(v, "shaping_turn_zero", p.shaping_turn_zero,
               "robust, with side_force_frequency_time > 0: the shaping's zero z taken at the "
               "compensated turn, z (d22 + 2 d22_v |v| + 3 d22_vv v^2) / d22 with v = u times the "
               "low-passed compensation's sideslip (the sway damping linearized there), instead "
               "of at v = 0; auto = on in the robust profile");
}

/// The external sway force b_v implied by the FCDO's estimate (eq. 29), filtered and shaped for
/// the model sideslip of the course-to-heading correction.
class SideForceChannel {
 public:
  /// The resolved channel.
  struct Config {
    double filter_time = 0.0;     ///< tau (s) of the second-order low pass; 0 = unfiltered
    double frequency_time = 0.0;  ///< T_w (s) of the frequency estimate; 0 = no shaping
    bool turn_zero = false;       ///< the shaping's zero z taken at the compensated turn
  };
  /// The channel's state.
  struct State {
    SecondOrderLowPassState filter;     ///< of b
    FrequencyEstimatorState frequency;  ///< of y1: its level and frequency
    double yaw_moment = 0.0;            ///< the last period's applied yaw moment (N m)
    /// Equal when every state is equal.
    bool operator==(const State&) const = default;
  };

  /// Robust, with the model sideslip: tau = 2.5 / omega_h, omega_h = sqrt((c + k_r k_psi) / m33)
  /// the heading loop's natural frequency; T_w = 1 / z where the course has a zero z; the turn
  /// zero on. Paper: 0, 0, off.
  static Config resolve(const SideForceChannelParams& p, bool model_sideslip,
                        double heading_cross_weight, double k_r, double k_psi, RuleContext& rc);
  /// The resolved values as parameters (nothing auto).
  static SideForceChannelParams params_of(const Config& c);

  /// Active with the model sideslip and the FCDO on; T_beta is the course-to-heading filter's.
  SideForceChannel(const Config& c, const ControllerContext& ctx, bool active, double T_beta);

  /// True when the channel acts.
  bool on() const { return active_; }
  /// The external sway force of the FCDO's estimate e at m under the yaw moment acting (N m):
  /// `estimate`; the force the compensation takes, from the filter's states at the start of the
  /// period (the estimate itself before the filter's first step): `taken`. beta_m_filtered: the
  /// course-to-heading filter's sideslip, for the turn zero.
  void side_force(const Measurement& m, const FcdoEstimate& e, double yaw_moment,
                  double beta_m_filtered, double& estimate, double& taken) const;
  /// Steps the frequency estimate (on y1 before its step) and the filter by the control period
  /// with this period's estimate, and keeps the period's applied yaw moment.
  void advance(double estimate, double applied_yaw_moment);
  /// The last period's applied yaw moment (N m).
  double yaw_moment() const { return yaw_moment_; }

  /// Every state at its start (the filters not started, no yaw moment).
  void reset();
  /// True when the states of the parts that are on are finite.
  bool finite() const {
    const SecondOrderLowPassState& y = filter_.state();
    return all_finite(y.y1, y.y2, yaw_moment_) && (!frequency_ || frequency_->finite());
  }
  /// The states into s (those of a part that is off are left as they are).
  void save(State& s) const;
  /// The states (save() into a fresh State).
  State state() const {
    State s;
    save(s);
    return s;
  }
  /// Sets the states (a fault restores the states before the update).
  void set_state(const State& s);
  /// The resolved configuration.
  const Config& config() const { return c_; }

 private:
  Config c_;
  bool active_ = false;
  VesselParams nominal_;
  ManeuveringTerms terms_;
  bool extra_ = false;
  double T_beta_ = 0.0;
  bool filtered_ = false;                        // tau > 0 and active
  bool turn_zero_ = false;                       // with the shaping, on a course with a zero
  SecondOrderLowPass filter_;                    // a placeholder time constant when off
  std::optional<FrequencyEstimator> frequency_;  // with the shaping only
  SideForceShaping shaping_;                     // its constants
  double yaw_moment_ = 0.0;
};

inline void SideForceChannel::side_force(const Measurement& m, const FcdoEstimate& e,
                                         double yaw_moment, double beta_m_filtered,
                                         double& estimate, double& taken) const {
  // The FCDO's lumped sway force d_v, eq. (29), holds what the diagonal nominal model leaves out
  // besides the external force b_v; r' is the observer's own yaw acceleration. Without m23 r'
  // the yaw loop's fast motion would come back through the compensation into psi_d.
  const VesselParams& M = nominal_;
  const NominalAccel diag = nominal_accel(M, m.u, m.v, m.r);
  const double n_v = sway_numerator(M, terms_, m.u, m.v, m.r, extra_);
  const double r_dot = diag.f_r + (yaw_moment + e.d_hat.r) / M.m33;
  estimate = e.d_hat.v - (n_v - M.m22 * diag.f_v) + terms_.m23 * r_dot;
  taken = estimate;
  // y1 + T_beta y1' of 1 / (tau s + 1)^2, whose T_beta y1' cancels the sideslip filter
  // 1 / (T_beta s + 1) that the compensation goes through next, to first order in the side
  // force: it reaches psi_d through 1 / (tau s + 1)^2 alone. Before the filter's first step (the
  // first update) the estimate itself, as if at rest on it.
  if (!filtered_ || !filter_.state().started) return;
  const double y1 = filter_.value(), y1_rate = filter_.rate();
  if (!frequency_) {
    taken = y1 + T_beta_ * y1_rate;
    return;
  }
  // The level m (a steady force) compensated as it is, the rest shaped for its frequency.
  const FrequencyEstimator& f = *frequency_;
  const double m_level = f.level(), m_rate = f.level_rate();
  // Turn zero: z = d22 / (m22 (rho - 1)) of the linear sway row with d22 replaced by the sway
  // damping linearized at the compensated turn's sway, d/dv of the v-only terms
  // (d22 + d22_v |v| + d22_vv v^2) v (maneuvering_model.hpp; the turn's d22_r |r| and
  // d23_v |v| r are left out: 0.091 against 0.10 rad/s at kappa 0.05 on the full CyberShip II,
  // docs/equations.md), v = u beta_m with the low-passed compensation's sideslip (tan beta ~
  // beta: within 4 % at 0.35 rad; the low-passed one, as the last period's root would close a
  // loop from the side force through the zero back into it within a period): the nonlinear
  // damping moves the zero from 0.022 to 0.07 rad/s in the sine's turns at 0.15 m/s.
  SideForceShaping sh = shaping_;
  if (turn_zero_) {
    const double v = std::abs(m.u * beta_m_filtered);
    const double d22 = nominal_.d22;
    sh.inv_zero *= d22 / (d22 + (2.0 * terms_.d22_v + 3.0 * terms_.d22_vv * v) * v);
  }
  taken = shaped_side_force(y1 - m_level, y1_rate - m_rate, f.frequency_squared(), sh) + m_level +
          T_beta_ * m_rate;
}

inline void SideForceChannel::advance(double estimate, double applied_yaw_moment) {
  if (frequency_ && filter_.state().started)
    frequency_->advance(filter_.value());  // of y1 before its step
  if (filtered_) filter_.advance(estimate);
  yaw_moment_ = applied_yaw_moment;
}

inline void SideForceChannel::save(State& s) const {
  s.filter = filter_.state();
  if (frequency_) s.frequency = frequency_->state();
  s.yaw_moment = yaw_moment_;
}

}  // namespace coxswain
