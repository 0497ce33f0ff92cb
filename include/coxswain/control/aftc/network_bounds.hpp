#pragma once
// Network bounds, robust AFTC (docs/equations.md, "No windup of the networks"): the network's term
// of eqs. (54), (67) is a loop gain g = c Theta_hat phi^2 added to omega = k / m, and the sampled
// error e(k+1) = (1 - h (omega + g + k_psi)) e(k) stays monotone only for h (omega + g + k_psi)
// < 1. Under saturation the paper's Theta_hat grows without a bound, so
//   g is bounded by gain_max,   Theta_hat is projected onto [0, Theta_max],
//   and while the input a law feeds saturates, eqs. (51) / (64) only leak (conditional
//   adaptation).
#include <limits>

#include "coxswain/control/aftc/rules.hpp"
#include "coxswain/control/single_parameter_nn.hpp"

namespace coxswain {

/// The network bounds as a scenario writes them (controller.aftc.*).
struct NetworkBoundsParams {
  double Theta_r_max = kAuto;    ///< projection bound of Theta_r_hat, eq. (51); 0 = none
  double Theta_u_max = kAuto;    ///< projection bound of Theta_u_hat, eq. (64); 0 = none
  double nn_gain_max_r = kAuto;  ///< bound of c_r Theta_r_hat phi_r^2 (1/s); 0 = none
  double nn_gain_max_u = kAuto;  ///< bound of c_u Theta_u_hat phi_u^2 (1/s); 0 = none
  Switch conditional_adaptation = Switch::automatic;  ///< eqs. (51), (64) leak only, saturated
};

/// The keys of the network bounds.
template <class V>
void visit_params(V& v, NetworkBoundsParams& p) {
  const Range nonneg_a = Range::nonnegative().or_auto();
  v.number("Theta_r_max", p.Theta_r_max, nonneg_a, "-",
           "robust: projection bound of Theta_r_hat, eq. (51); 0 = none");
  v.number("Theta_u_max", p.Theta_u_max, nonneg_a, "-",
           "robust: projection bound of Theta_u_hat, eq. (64); 0 = none");
  v.number("nn_gain_max_r", p.nn_gain_max_r, nonneg_a, "1/s",
           "robust: bound of the network gain c_r Theta_r_hat phi_r^2 in eq. (54); 0 = none");
  v.number("nn_gain_max_u", p.nn_gain_max_u, nonneg_a, "1/s",
           "robust: bound of the network gain c_u Theta_u_hat phi_u^2 in eq. (67); 0 = none");
  visit_switch(v, "conditional_adaptation", p.conditional_adaptation,
               "robust: eqs. (51), (64) only leak while their input saturates");
}

/// Bounds on the networks of eqs. (51), (54), (64), (67): the loop gains bounded, Theta_hat
/// projected, the adaptation conditional on the input not saturating. No state.
class NetworkBounds {
 public:
  /// The resolved bounds; 0 = none.
  struct Config {
    double theta_max_r = 0.0;  ///< projection bound of Theta_r_hat
    double theta_max_u = 0.0;  ///< projection bound of Theta_u_hat
    double gain_max_r = 0.0;   ///< bound of c_r Theta_r_hat phi_r^2 (1/s)
    double gain_max_u = 0.0;   ///< bound of c_u Theta_u_hat phi_u^2 (1/s)
    bool conditional = false;  ///< conditional adaptation
  };

  /// Robust: gain_max = min(omega, 1/h - omega (- k_psi for yaw)), Theta_max = gain_max / c,
  /// conditional adaptation on. Paper: all off.
  static Config resolve(const NetworkBoundsParams& p, double k_r, double k_psi, double k_u,
                        double c_r, double c_u, RuleContext& rc);
  /// The resolved values as parameters (nothing auto).
  static NetworkBoundsParams params_of(const Config& c) {
    return {c.theta_max_r, c.theta_max_u, c.gain_max_r, c.gain_max_u,
            c.conditional ? Switch::on : Switch::off};
  }

  /// The bounds of c.
  explicit NetworkBounds(const Config& c)
      : c_(c),
        gain_max_r_(bound_of(c.gain_max_r)),
        gain_max_u_(bound_of(c.gain_max_u)),
        theta_max_r_(bound_of(c.theta_max_r)),
        theta_max_u_(bound_of(c.theta_max_u)) {}

  /// True when any bound acts.
  bool on() const {
    return c_.theta_max_r > 0.0 || c_.theta_max_u > 0.0 || c_.gain_max_r > 0.0 ||
           c_.gain_max_u > 0.0 || c_.conditional;
  }
  /// The yaw loop gain g = c_r Theta_r_hat phi_r^2 of eq. (54) (1/s), bounded.
  double gain_r(double g) const { return g > gain_max_r_ ? gain_max_r_ : g; }
  /// The surge loop gain g = c_u Theta_u_hat phi_u^2 of eq. (67) (1/s), bounded.
  double gain_u(double g) const { return g > gain_max_u_ ? gain_max_u_ : g; }
  /// Whether eq. (51) / (64) grows this period (false: leakage only) for a saturated input.
  bool grows(bool saturated) const { return !(c_.conditional && saturated); }
  /// Theta_hat projected onto [0, Theta_max] after its step.
  void project(SingleParameterEstimator& theta_r, SingleParameterEstimator& theta_u) const {
    theta_r.bound(theta_max_r_);
    theta_u.bound(theta_max_u_);
  }

  /// The resolved bounds.
  const Config& config() const { return c_; }

 private:
  // A bound of the configuration with its 0 (none) held as +infinity, which nothing exceeds:
  // no period asks whether a bound is set, and every value is bounded as before (NaN included).
  static double bound_of(double b) { return b > 0.0 ? b : std::numeric_limits<double>::infinity(); }

  Config c_;
  double gain_max_r_, gain_max_u_, theta_max_r_, theta_max_u_;
};

}  // namespace coxswain
