#include "coxswain/control/aftc/noise_filter.hpp"

namespace coxswain {

NoiseFilter::Config NoiseFilter::resolve(const NoiseFilterParams& p, RuleContext& rc) {
  const bool noisy = rc.robust && rc.ctx.measurement_noise.any();
  return {rc.log.derive("noise_filter", p.noise_filter, noisy ? kNoisyTimeConstant : 0.0,
                        !rc.robust ? "paper: 0"
                        : noisy    ? "robust, noisy sensors: 0.5 s"
                                   : "robust, exact measurements: 0 (off)")};
}

}  // namespace coxswain
