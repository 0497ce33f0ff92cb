#include "coxswain/control/aftc/command_filter.hpp"

namespace coxswain {

CommandFilter::Config CommandFilter::resolve(const CommandFilterParams& p, RuleContext& rc) {
  const bool noisy = rc.robust && rc.ctx.measurement_noise.any();
  return {rc.log.derive("command_filter", p.command_filter,
                        noisy ? kNoisyPeriods * rc.ctx.control_period : 0.0,
                        !rc.robust ? "paper: 0"
                        : noisy    ? "robust, noisy sensors: 2 h"
                                   : "robust, exact measurements: 0 (off)")};
}

}  // namespace coxswain
