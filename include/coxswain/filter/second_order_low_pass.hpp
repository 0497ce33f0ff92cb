#pragma once
// A critically damped second-order low pass 1 / (tau s + 1)^2 with the rate of its output,
// discretized exactly for an input held over the period (zero-order hold, as the sideslip filter
// of guidance/ialos.cpp). Robust AFTC's side-force filter (docs/equations.md, "Side-force filter").

#include "coxswain/core/math.hpp"

namespace coxswain {

/// The states of a SecondOrderLowPass.
struct SecondOrderLowPassState {
  double y1 = 0.0;       ///< output (input unit)
  double y2 = 0.0;       ///< first stage: y2' = (input - y2) / tau, y1' = (y2 - y1) / tau
  bool started = false;  ///< false until the first advance(), which puts it at rest on its input
  /// Equal when every state is equal (member by member).
  bool operator==(const SecondOrderLowPassState&) const = default;
};

/// A critically damped low pass 1 / (tau s + 1)^2: two first-order stages, each discretized exactly
/// for an input held over the step.
class SecondOrderLowPass {
 public:
  /// The filter of time constant tau (s) stepped by h (s), its factors computed once. Throws
  /// std::invalid_argument unless both are finite numbers > 0.
  SecondOrderLowPass(double time_constant, double h);

  /// The output y1 (input unit).
  double value() const { return s_.y1; }
  /// The output's rate y1' = (y2 - y1) / tau at the states now (input unit per s).
  double rate() const { return (s_.y2 - s_.y1) / tau_; }
  /// The first call puts the filter at rest on `input`; every later one steps it by h with
  /// `input` held over the step.
  void advance(double input) {
    if (!s_.started) {
      s_ = {input, input, true};
      return;
    }
    // exp(A h) = e [[1, h / tau], [0, 1]] for A = [[-1, 1], [0, -1]] / tau on (y1, y2); the held
    // input adds (1 - e - g) to y1 and (1 - e) to y2, so that a constant input is a fixed point.
    const double y1 = e_ * s_.y1 + g_ * s_.y2 + in1_ * input;
    s_.y2 = e_ * s_.y2 + in2_ * input;
    s_.y1 = y1;
  }

  /// True when both stages are finite.
  bool finite() const { return all_finite(s_.y1, s_.y2); }
  /// Its states.
  const SecondOrderLowPassState& state() const { return s_; }
  /// Sets its states.
  void set_state(const SecondOrderLowPassState& s) { s_ = s; }
  /// tau (s).
  double time_constant() const { return tau_; }

 private:
  double tau_;
  double h_;                      // the step the factors below are for (s)
  double e_ = 0.0, g_ = 0.0;      // exp(-h / tau) and h / tau exp(-h / tau)
  double in1_ = 0.0, in2_ = 0.0;  // 1 - e - g and 1 - e
  SecondOrderLowPassState s_;
};

}  // namespace coxswain
