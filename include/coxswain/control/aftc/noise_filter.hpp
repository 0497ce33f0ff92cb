#pragma once
// Noise filter, robust AFTC (docs/equations.md, "Noise filter"): with noisy measurements (through
// the navigation filter) two terms of eqs. (54) and (67) carry most of the estimate's noise into
// the command. The FCDO (eqs. 29) is a high-gain observer of the momentum M nu: its d_hat moves
// with every jump of the velocity estimate, times M and its gains. TD3 (eq. 47) differentiates
// psi_d twice: psi_dc'' carries the position's noise (through y_e of eq. 17) times iota1^2. The
// unit takes the d_hat of the surge and yaw laws (eqs. 54, 67) and the psi_dc'' of eq. (49)
// through a first-order low pass of time constant T_n,
//   x_f(k) = x_f(k-1) + (1 - exp(-h / T_n)) (x(k) - x_f(k-1)),
// and leaves the rest as printed: the FCDO's own loop (eq. 28) runs on its unfiltered d_hat, the
// error feedback of the laws is unfiltered, and psi_dc' (the rate the heading loop tracks) is
// TD3's. Started at rest (d_hat = 0 and psi_dc'' = 0, as the FCDO and TD3 start).
#include <cmath>

#include "coxswain/control/aftc/rules.hpp"
#include "coxswain/control/controller.hpp"
#include "coxswain/core/math.hpp"
#include "coxswain/core/types.hpp"

namespace coxswain {

/// The noise filter as a scenario writes it (controller.aftc.noise_filter).
struct NoiseFilterParams {
  double noise_filter = kAuto;  ///< T_n (s); 0 = off
};

/// The key of the noise filter.
template <class V>
void visit_params(V& v, NoiseFilterParams& p) {
  v.number("noise_filter", p.noise_filter, Range::nonnegative().or_auto(), "s",
           "robust: d_hat in eqs. (54), (67) and psi_dc'' in eq. (49) through a first-order low "
           "pass of this time constant, against measurement noise (auto: 0.5 s with noisy "
           "sensors, else 0); 0 = off");
}

/// d_hat (surge, yaw) and psi_dc'' through a first-order low pass (exact for an input held over
/// the period).
class NoiseFilter {
 public:
  /// The resolved filter.
  struct Config {
    double time_constant = 0.0;  ///< T_n (s); 0 = off
  };
  /// The filter's state.
  struct State {
    double d_u = 0.0;          ///< filtered surge d_hat (N)
    double d_r = 0.0;          ///< filtered yaw d_hat (N m)
    double psi_dc_ddot = 0.0;  ///< filtered psi_dc'' (rad/s^2)
    /// Equal when every member is equal.
    bool operator==(const State&) const = default;
  };

  /// The time constant of the robust profile's rule with noisy measurements (s).
  static constexpr double kNoisyTimeConstant = 0.5;

  /// The robust profile: kNoisyTimeConstant where the context's measurements are noisy
  /// (ControllerContext::measurement_noise), else 0 (off); the paper profile: 0. A value given
  /// wins.
  static Config resolve(const NoiseFilterParams& p, RuleContext& rc);
  /// The resolved value as a parameter (nothing auto).
  static NoiseFilterParams params_of(const Config& c) { return {c.time_constant}; }

  /// Active with T_n > 0.
  NoiseFilter(const Config& c, double h)
      : c_(c), factor_(c.time_constant > 0.0 ? 1.0 - std::exp(-h / c.time_constant) : 0.0) {}

  /// True when the filter acts.
  bool on() const { return factor_ > 0.0; }
  /// d_hat's surge and yaw components (and not sway's, which the law does not use) and
  /// psi_dc'' stepped towards this period's values over the period; both replaced by the
  /// filtered ones.
  void smooth(BodyForce& d_hat, double& psi_dc_ddot) {
    s_.d_u += factor_ * (d_hat.u - s_.d_u);
    s_.d_r += factor_ * (d_hat.r - s_.d_r);
    s_.psi_dc_ddot += factor_ * (psi_dc_ddot - s_.psi_dc_ddot);
    d_hat.u = s_.d_u;
    d_hat.r = s_.d_r;
    psi_dc_ddot = s_.psi_dc_ddot;
  }
  /// At rest: every filtered value 0.
  void reset() { s_ = State{}; }
  /// True when every filtered value is finite.
  bool finite() const { return all_finite(s_.d_u, s_.d_r, s_.psi_dc_ddot); }
  /// The filter's state.
  const State& state() const { return s_; }
  /// Sets the filter's state (a fault restores the state before the update).
  void set_state(const State& s) { s_ = s; }
  /// The resolved filter.
  const Config& config() const { return c_; }

 private:
  Config c_;
  double factor_;  // 1 - exp(-h / T_n); 0 when off
  State s_;
};

}  // namespace coxswain
