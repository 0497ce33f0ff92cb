#include "coxswain/control/side_force_shaping.hpp"

#include <algorithm>

namespace coxswain {

SideForceShaping side_force_shaping(double zero, double filter_time, double sideslip_filter_time) {
  return {zero > 0.0 ? 1.0 / zero : 0.0, filter_time, sideslip_filter_time,
          1.0 / (filter_time * filter_time)};
}

double shaped_side_force(double y1, double y1_rate, double w2, const SideForceShaping& s) {
  w2 = std::clamp(w2, 0.0, s.max_frequency2);
  // c = g (1 + j a) (1 + j b) (c_r + j c_i) with a = x q, b = w T_beta, c_r = 1 - w^2 tau^2,
  // c_i = 2 w tau. With a / w = q / z: a b = (q / z) T_beta w^2, and (a + b) c_i and the
  // imaginary part over w carry w^2 or nothing: no square root, finite at w = 0.
  const double x2 = w2 * s.inv_zero * s.inv_zero;
  const double g = 1.0 / (1.0 + x2), q = x2 * g;
  const double tau = s.filter_time, T = s.sideslip_filter_time;
  const double a_per_w = q * s.inv_zero;
  const double one_minus_ab = 1.0 - a_per_w * T * w2, lead = a_per_w + T;
  const double c_r = 1.0 - w2 * tau * tau;
  const double re = g * (one_minus_ab * c_r - lead * 2.0 * tau * w2);
  const double im_per_w = g * (one_minus_ab * 2.0 * tau + lead * c_r);
  return re * y1 + im_per_w * y1_rate;
}

}  // namespace coxswain
