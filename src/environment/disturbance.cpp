#include "coxswain/environment/disturbance.hpp"

#include "coxswain/core/math.hpp"

namespace coxswain {
namespace {
constexpr double kCos = kPi / 2.0;  // a cos(w t) = a sin(w t + pi/2)
}

std::optional<Disturbance> find_disturbance_preset(std::string_view name) {
  Disturbance d;
  if (name == "none") return d;
  if (name == "paper-weak") {  // eq. (94)
    d.u.add(2.0, 0.1, 0.0);
    d.u.add(1.0, 0.05, kCos);
    d.v.add(1.0, 0.05, 0.0);
    d.r.add(2.0, 0.1, 0.0);
    d.r.add(0.2, 0.05, kCos);
    return d;
  }
  if (name == "paper-strong") {  // eq. (95)
    d.u.add(3.0, 0.1, 0.0);
    d.u.add(1.5, 0.05, kCos);
    d.v.add(2.0, 0.05, 0.0);
    d.r.add(2.0, 0.1, 0.0);
    d.r.add(3.0, 0.05, kCos);
    return d;
  }
  return std::nullopt;
}

}  // namespace coxswain
