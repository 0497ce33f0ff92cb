#pragma once
// The frequency of a narrowband signal, estimated online from the signal and its second
// derivative: w^2 = E[-p p''] / E[p^2] over an exponential window, p the signal through a
// critically damped low pass (which gives p''). For a sinusoid p = A sin(w t + phi) of any
// amplitude and phase, -p p'' = w^2 p^2 at every instant, so the ratio is w^2 exactly, without
// ripple whatever the window (the ratio E[p'^2] / E[p^2] ripples at 2 w unless the window is many
// periods long). A constant part B adds B^2 to E[p^2] alone: for B + A sin the estimate is
// w sqrt(A^2 / 2 / (B^2 + A^2 / 2)), below w. Robust AFTC's side-force shaping
// (docs/equations.md, "Side-force shaping").
#include "coxswain/filter/second_order_low_pass.hpp"

namespace coxswain {

struct FrequencyEstimatorState {
  SecondOrderLowPassState prefilter;  // p and its first stage
  double power[2] = {};               // E[p^2], two cascaded exponential averages
  double curvature[2] = {};           // E[-p p''], the same
};

class FrequencyEstimator {
 public:
  /// Throws std::invalid_argument unless both times are finite numbers > 0 (s): the low pass's
  /// time constant and that of each of the two cascaded averages.
  FrequencyEstimator(double prefilter_time, double averaging_time);

  /// The estimate (rad/s): sqrt(max(0, E[-p p'']) / E[p^2]), 0 while E[p^2] is 0.
  double frequency() const;
  /// The first call puts the low pass at rest on `input`; every later one steps the low pass and
  /// the averages by h with `input` held over the step.
  void advance(double input, double h);

  const FrequencyEstimatorState& state() const { return s_; }
  void set_state(const FrequencyEstimatorState& s) {
    s_ = s;
    prefilter_.set_state(s.prefilter);
  }

 private:
  SecondOrderLowPass prefilter_;
  double averaging_time_;
  double h_ = 0.0, a_ = 0.0;  // the step and 1 - exp(-h / averaging_time) (fixed in a run)
  FrequencyEstimatorState s_;
};

}  // namespace coxswain
