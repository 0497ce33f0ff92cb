#include "coxswain/filter/frequency_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace coxswain {

FrequencyEstimator::FrequencyEstimator(double prefilter_time, double averaging_time,
                                       double level_time, double h)
    : prefilter_(prefilter_time, h), level_(level_time, h) {
  if (!(averaging_time > 0.0) || !std::isfinite(averaging_time))
    throw std::invalid_argument("the frequency estimator needs a finite averaging time > 0");
  a_ = 1.0 - std::exp(-h / averaging_time);
  inv_tau2_ = 1.0 / (prefilter_time * prefilter_time);
}

void FrequencyEstimator::set_state(const FrequencyEstimatorState& s) {
  level_.set_state(s.level);
  prefilter_.set_state(s.prefilter);
  for (int i = 0; i < 2; ++i) {
    power_[i] = s.power[i];
    curvature_[i] = s.curvature[i];
  }
}

double FrequencyEstimator::frequency() const {
  return std::sqrt(frequency_squared());
}

}  // namespace coxswain
