#include "coxswain/filter/frequency_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace coxswain {

FrequencyEstimator::FrequencyEstimator(double prefilter_time, double averaging_time,
                                       double level_time)
    : prefilter_(prefilter_time), level_(level_time), averaging_time_(averaging_time) {
  if (!(averaging_time_ > 0.0) || !std::isfinite(averaging_time_))
    throw std::invalid_argument("the frequency estimator needs a finite averaging time > 0");
}

double FrequencyEstimator::frequency_squared() const {
  if (!(s_.power[1] > 0.0)) return 0.0;
  return std::max(0.0, s_.curvature[1]) / s_.power[1];
}

double FrequencyEstimator::frequency() const {
  return std::sqrt(frequency_squared());
}

void FrequencyEstimator::advance(double input, double h) {
  const SecondOrderLowPassState& p = prefilter_.state();
  const bool started = p.started;
  if (!started) level_.advance(input, h);  // at rest on the first input
  const double centred = input - level_.value();
  if (started) {
    if (h != h_) {  // exp() once per run, not every period
      h_ = h;
      a_ = 1.0 - std::exp(-h / averaging_time_);
      const double tau = prefilter_.time_constant();
      inv_tau2_ = 1.0 / (tau * tau);
    }
    // p'' of 1 / (tau s + 1)^2 at the states now: (its input, the centred one, - 2 y2 + y1) /
    // tau^2.
    const double p_ddot = (centred - 2.0 * p.y2 + p.y1) * inv_tau2_;
    s_.power[0] += a_ * (p.y1 * p.y1 - s_.power[0]);
    s_.curvature[0] += a_ * (-p.y1 * p_ddot - s_.curvature[0]);
    s_.power[1] += a_ * (s_.power[0] - s_.power[1]);
    s_.curvature[1] += a_ * (s_.curvature[0] - s_.curvature[1]);
  }
  prefilter_.advance(centred, h);
  s_.prefilter = prefilter_.state();
  if (started) level_.advance(input, h);
  s_.level = level_.state();
}

}  // namespace coxswain
