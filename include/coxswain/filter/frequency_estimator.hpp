#pragma once
// The frequency of a narrowband signal, estimated online from the signal and its second
// derivative: w^2 = E[-p p''] / E[p^2] over an exponential window, p the signal through a
// critically damped low pass (which gives p''). For a sinusoid p = A sin(w t + phi) of any
// amplitude and phase, -p p'' = w^2 p^2 at every instant, so the ratio is w^2 exactly, without
// ripple whatever the window (the ratio E[p'^2] / E[p^2] ripples at 2 w unless the window is many
// periods long). A constant part B adds B^2 to E[p^2] alone: for B + A sin the estimate is
// w sqrt(A^2 / 2 / (B^2 + A^2 / 2)), below w; hence the level: the input through a critically
// damped low pass 1 / (T_m s + 1)^2, subtracted before the low pass above, so that a tone riding
// on a slowly varying level (a steady force and a periodic one) is estimated on its own (second
// order: a tone of frequency w leaks into the level by 1 / (1 + (w T_m)^2), not 1 / |1 + j w T_m|).
// Robust AFTC's side-force shaping (docs/equations.md, "Side-force shaping").
#include <algorithm>

#include "coxswain/filter/second_order_low_pass.hpp"

namespace coxswain {

/// The states of a FrequencyEstimator.
struct FrequencyEstimatorState {
  SecondOrderLowPassState level;      ///< the input's slow average, removed before the low pass
  SecondOrderLowPassState prefilter;  ///< p (of the input less the level) and its first stage
  double power[2] = {};               ///< E[p^2], two cascaded exponential averages
  double curvature[2] = {};           ///< E[-p p''], the same
  /// Equal when every state is equal (member by member).
  bool operator==(const FrequencyEstimatorState&) const = default;
};

/// Estimates the frequency of a signal as w^2 = E[-p p''] / E[p^2] over two cascaded exponential
/// windows, behind a critically damped low pass, less the signal's level (docs/equations.md,
/// "Side-force shaping").
class FrequencyEstimator {
 public:
  /// Stepped by h (s), its factors computed once. Throws std::invalid_argument unless the times
  /// are finite numbers > 0 (s): the low pass's time constant, that of each of the two cascaded
  /// averages, the level's, and h.
  FrequencyEstimator(double prefilter_time, double averaging_time, double level_time, double h);

  /// The estimate (rad/s): sqrt(max(0, E[-p p'']) / E[p^2]), 0 while E[p^2] is 0; and its
  /// square, without the root.
  double frequency() const;
  /// The estimate's square ((rad/s)^2), without the root.
  double frequency_squared() const {
    return power_[1] > 0.0 ? std::max(0.0, curvature_[1]) / power_[1] : 0.0;
  }
  /// The level m (input unit) and its rate (input unit per s).
  double level() const { return level_.value(); }
  /// The level's rate (input unit per s).
  double level_rate() const { return level_.rate(); }
  /// The first call puts the level on `input` and the low pass at rest; every later one steps
  /// the low pass, the averages and the level by h with `input` held over the step.
  void advance(double input) {
    const SecondOrderLowPassState& p = prefilter_.state();
    const bool started = p.started;
    if (!started) level_.advance(input);  // at rest on the first input
    const double centred = input - level_.value();
    if (started) {
      // p'' of 1 / (tau s + 1)^2 at the states now: (its input, the centred one, - 2 y2 + y1) /
      // tau^2.
      const double p_ddot = (centred - 2.0 * p.y2 + p.y1) * inv_tau2_;
      power_[0] += a_ * (p.y1 * p.y1 - power_[0]);
      curvature_[0] += a_ * (-p.y1 * p_ddot - curvature_[0]);
      power_[1] += a_ * (power_[0] - power_[1]);
      curvature_[1] += a_ * (curvature_[0] - curvature_[1]);
    }
    prefilter_.advance(centred);
    if (started) level_.advance(input);
  }

  /// All states, gathered (the low passes hold their own; only the averages live here).
  FrequencyEstimatorState state() const {
    return {
        level_.state(), prefilter_.state(), {power_[0], power_[1]}, {curvature_[0], curvature_[1]}};
  }
  /// Sets all states (a fault restores the states before the update).
  void set_state(const FrequencyEstimatorState& s);
  /// True when every state is finite.
  bool finite() const {
    const SecondOrderLowPassState &l = level_.state(), &p = prefilter_.state();
    return all_finite(l.y1, l.y2, p.y1, p.y2, power_[0], power_[1], curvature_[0], curvature_[1]);
  }

 private:
  SecondOrderLowPass prefilter_, level_;
  double a_;                                  // 1 - exp(-h / averaging_time)
  double inv_tau2_;                           // 1 / tau^2 of the low pass
  double power_[2] = {}, curvature_[2] = {};  // FrequencyEstimatorState's averages
};

}  // namespace coxswain
