#include "coxswain/filter/second_order_low_pass.hpp"

#include <cmath>
#include <stdexcept>

namespace coxswain {

SecondOrderLowPass::SecondOrderLowPass(double time_constant, double h)
    : tau_(time_constant), h_(h) {
  if (!(tau_ > 0.0) || !std::isfinite(tau_))
    throw std::invalid_argument("the second-order low pass needs a finite time constant > 0");
  if (!(h > 0.0) || !std::isfinite(h))
    throw std::invalid_argument("the second-order low pass needs a finite step > 0");
  e_ = std::exp(-h / tau_);
  g_ = h / tau_ * e_;
  in1_ = 1.0 - e_ - g_;
  in2_ = 1.0 - e_;
}

}  // namespace coxswain
