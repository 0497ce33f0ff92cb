#include "coxswain/control/aftc/command_filter.hpp"

namespace coxswain {

CommandFilter::Config CommandFilter::resolve(const CommandFilterParams& p, RuleContext& rc) {
  return {rc.log.derive("command_filter", p.command_filter, 0.0,
                        rc.robust ? "robust: 0 (off)" : "paper: 0")};
}

}  // namespace coxswain
