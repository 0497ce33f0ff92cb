#include "coxswain/filter/second_order_low_pass.hpp"

#include <cmath>
#include <stdexcept>

namespace coxswain {

SecondOrderLowPass::SecondOrderLowPass(double time_constant) : tau_(time_constant) {
  if (!(tau_ > 0.0) || !std::isfinite(tau_))
    throw std::invalid_argument("the second-order low pass needs a finite time constant > 0");
}

void SecondOrderLowPass::advance(double input, double h) {
  if (!s_.started) {
    s_ = {input, input, true};
    return;
  }
  if (h != h_) {  // exp() once per run, not every period
    h_ = h;
    e_ = std::exp(-h / tau_);
    g_ = h / tau_ * e_;
  }
  // exp(A h) = e [[1, h / tau], [0, 1]] for A = [[-1, 1], [0, -1]] / tau on (y1, y2); the held
  // input adds (1 - e - g) to y1 and (1 - e) to y2, so that a constant input is a fixed point.
  const double y1 = e_ * s_.y1 + g_ * s_.y2 + (1.0 - e_ - g_) * input;
  s_.y2 = e_ * s_.y2 + (1.0 - e_) * input;
  s_.y1 = y1;
}

}  // namespace coxswain
