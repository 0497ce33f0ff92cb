#include "coxswain/control/controller.hpp"

#include <cmath>

namespace coxswain {

bool Controller::reject_nonfinite(const Measurement& m) {
  fault_ = !(std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.psi) &&
             std::isfinite(m.u) && std::isfinite(m.v) && std::isfinite(m.r) && std::isfinite(m.t));
  return fault_;
}

Wrench Controller::safe_command() const {
  return ctx_.achievable(Wrench{0.0, 0.0});
}

}  // namespace coxswain
