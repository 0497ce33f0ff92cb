#include "coxswain/environment/current.hpp"

#include <algorithm>
#include <cmath>

namespace coxswain {

CurrentProcess::CurrentProcess(const CurrentSpec& spec, double h)
    : spec_(spec), now_(spec.mean), rng_(spec.variation.seed) {
  if (!spec.varying()) return;
  a_ = std::exp(-h / spec.variation.time_constant);
  const double g = std::sqrt(1.0 - a_ * a_);  // keeps the stationary variance sigma^2
  gain_speed_ = spec.variation.speed_std * g;
  gain_direction_ = spec.variation.direction_std * g;
}

void CurrentProcess::advance() {
  if (!spec_.varying()) return;
  const CurrentVariation& v = spec_.variation;
  // Two samples every period, speed first, whatever the sigmas: the direction's samples do not
  // depend on whether the speed varies.
  const double n_speed = sample_normal(rng_, 0.0, 1.0);
  const double n_direction = sample_normal(rng_, 0.0, 1.0);
  // The saturating element acts on the state, so that the process leaves a bound at once when
  // its noise turns (Fossen 2021, sec. 10.3).
  dev_speed_ = std::clamp(a_ * dev_speed_ + gain_speed_ * n_speed, v.speed_min - spec_.mean.speed,
                          v.speed_max - spec_.mean.speed);
  dev_direction_ = std::clamp(a_ * dev_direction_ + gain_direction_ * n_direction,
                              -v.direction_bound, v.direction_bound);
  now_.speed = spec_.mean.speed + dev_speed_;
  now_.direction = spec_.mean.direction + dev_direction_;
}

}  // namespace coxswain
