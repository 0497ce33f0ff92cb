#include "coxswain/control/side_force_shaping.hpp"

#include <algorithm>

namespace coxswain {

double shaped_side_force(double y1, double y1_rate, double w, const SideForceShaping& s) {
  w = std::clamp(w, 0.0, s.max_frequency);
  const double x2 = s.zero > 0.0 ? (w / s.zero) * (w / s.zero) : 0.0;
  const double g = 1.0 / (1.0 + x2), q = x2 / (1.0 + x2);
  // c = g (1 + j a) (1 + j b) (c_r + j c_i) with a = x q, b = w T_beta, c_r = 1 - w^2 tau^2,
  // c_i = 2 w tau; a / w = q / z stays finite as w -> 0.
  const double a_per_w = s.zero > 0.0 ? q / s.zero : 0.0;
  const double a = a_per_w * w, b = w * s.sideslip_filter_time, tau = s.filter_time;
  const double c_r = 1.0 - w * w * tau * tau;
  const double re = g * ((1.0 - a * b) * c_r - (a + b) * 2.0 * w * tau);
  const double im_per_w =
      g * ((1.0 - a * b) * 2.0 * tau + (a_per_w + s.sideslip_filter_time) * c_r);
  return re * y1 + im_per_w * y1_rate;
}

}  // namespace coxswain
