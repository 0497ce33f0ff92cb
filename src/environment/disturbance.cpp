#include "coxswain/environment/disturbance.hpp"

#include <cmath>

#include "coxswain/core/math.hpp"

namespace coxswain {
namespace {
constexpr double kCos = kPi / 2.0;  // a cos(w t) = a sin(w t + pi/2)
}

void DisturbancePhasors::reset(const Disturbance& d, double t, double dt) {
  const DisturbanceSignal* axes[3] = {&d.u, &d.v, &d.r};
  count_ = 0;
  for (int a = 0; a < 3; ++a) {
    constant_[a] = axes[a]->constant;
    for (std::size_t k = 0; k < axes[a]->count; ++k) {
      const SinusoidTerm& term = axes[a]->terms[k];
      const double angle = term.omega * t + term.phase;
      terms_[count_++] = {term.amplitude,
                          std::cos(angle),
                          std::sin(angle),
                          std::cos(0.5 * term.omega * dt),
                          std::sin(0.5 * term.omega * dt),
                          a};
    }
  }
}

BodyForce DisturbancePhasors::now() const {
  double out[3] = {constant_[0], constant_[1], constant_[2]};
  for (std::size_t k = 0; k < count_; ++k) out[terms_[k].axis] += terms_[k].amp * terms_[k].s;
  return {out[0], out[1], out[2]};
}

void DisturbancePhasors::step_half() {
  for (std::size_t k = 0; k < count_; ++k) {
    Term& g = terms_[k];
    const double c = g.c, s = g.s;
    g.c = c * g.rot_c - s * g.rot_s;  // angle addition: rotate by omega dt / 2
    g.s = s * g.rot_c + c * g.rot_s;
  }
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
