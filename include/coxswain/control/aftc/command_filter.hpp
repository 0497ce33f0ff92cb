#pragma once
// Command filter, robust AFTC (docs/equations.md, "Command filter"): with noisy measurements
// (through the navigation filter) every term of eqs. (54) and (67) carries the estimate's noise
// into the command, and the inputs thrash across their range without changing sign every period
// (the field battery's activity, docs/field.md). The unit takes the command of eqs. (54), (67)
// through a first-order low pass of time constant T_f,
//   tau_f(k) = tau_f(k-1) + (1 - exp(-h / T_f)) (tau(k) - tau_f(k-1)),
// before eq. (6): the filtered command is what the controller returns, what eq. (6) saturates
// and what eq. (28) integrates, so the observer sees the force that acts. Started at the force
// that holds the measured velocity. With noisy measurements the robust profile's rule sets
// T_f = 2 h: the navigation filter corrects its estimate at every measurement, so at a
// measurement rate near the control rate the estimate (and with it the command) jumps from
// period to period; T_f = 2 h quarters that jitter at the Nyquist frequency, gain
// a / (2 - a) with a = 1 - exp(-1 / 2), for a lag of 2 h.
#include <cmath>

#include "coxswain/control/aftc/rules.hpp"
#include "coxswain/core/math.hpp"
#include "coxswain/core/types.hpp"

namespace coxswain {

/// The command filter as a scenario writes it (controller.aftc.command_filter).
struct CommandFilterParams {
  double command_filter = kAuto;  ///< T_f (s); 0 = off
};

/// The key of the command filter.
template <class V>
void visit_params(V& v, CommandFilterParams& p) {
  v.number("command_filter", p.command_filter, Range::nonnegative().or_auto(), "s",
           "robust: the command of eqs. (54), (67) through a first-order low pass of this time "
           "constant before eq. (6), against measurement noise (auto: 2 h with noisy sensors, "
           "else 0); 0 = off");
}

/// The command of eqs. (54), (67) through a first-order low pass (exact for a command held over
/// the period).
class CommandFilter {
 public:
  /// The resolved filter.
  struct Config {
    double time_constant = 0.0;  ///< T_f (s); 0 = off
  };
  /// The filter's state.
  struct State {
    Wrench filtered;  ///< the last filtered command (N, N m)
    /// Equal when both components are equal.
    bool operator==(const State& o) const {
      return filtered.tau_u == o.filtered.tau_u && filtered.tau_r == o.filtered.tau_r;
    }
  };

  /// T_f of the robust profile's rule with noisy measurements, in control periods.
  static constexpr double kNoisyPeriods = 2.0;

  /// The robust profile: kNoisyPeriods control periods where the context's measurements are
  /// noisy (ControllerContext::measurement_noise), else 0 (off); the paper profile: 0. A value
  /// given wins.
  static Config resolve(const CommandFilterParams& p, RuleContext& rc);
  /// The resolved value as a parameter (nothing auto).
  static CommandFilterParams params_of(const Config& c) { return {c.time_constant}; }

  /// Active with T_f > 0.
  CommandFilter(const Config& c, double h)
      : c_(c), factor_(c.time_constant > 0.0 ? 1.0 - std::exp(-h / c.time_constant) : 0.0) {}

  /// True when the filter acts.
  bool on() const { return factor_ > 0.0; }
  /// The command stepped towards `cmd` over the period: the filtered command.
  void smooth(Wrench& cmd) {
    s_.filtered.tau_u += factor_ * (cmd.tau_u - s_.filtered.tau_u);
    s_.filtered.tau_r += factor_ * (cmd.tau_r - s_.filtered.tau_r);
    cmd = s_.filtered;
  }
  /// At rest on `hold` (the force that holds the measured velocity).
  void reset(const Wrench& hold) { s_.filtered = hold; }
  /// True when the filtered command is finite.
  bool finite() const { return all_finite(s_.filtered.tau_u, s_.filtered.tau_r); }
  /// The filter's state.
  const State& state() const { return s_; }
  /// Sets the filter's state (a fault restores the state before the update).
  void set_state(const State& s) { s_ = s; }
  /// The resolved filter.
  const Config& config() const { return c_; }

 private:
  Config c_;
  double factor_;  // 1 - exp(-h / T_f); 0 when off
  State s_;
};

}  // namespace coxswain
