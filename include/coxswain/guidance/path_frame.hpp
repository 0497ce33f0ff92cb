#pragma once
// Path-tangential frame quantities shared by every LOS-type guidance law (eqs. 7-10, 19).
#include <cmath>

#include "coxswain/core/math.hpp"
#include "coxswain/path/path.hpp"

namespace coxswain {

/// Smallest |p'(theta)| guidance divides by: guards a degenerate path tangent (m per unit theta).
inline constexpr double kMinPathSpeed = 1e-9;

struct PathFrame {
  double gamma_p = 0.0;         // path course, eq. (9) (rad)
  double dgamma_dtheta = 0.0;   // d gamma_p / d theta from p' and p'' (rad per unit theta)
  double path_speed = 1.0;      // |p'(theta)| (m per unit theta)
  double x_e = 0.0, y_e = 0.0;  // along- and cross-track error, eq. (10) (m)
};

/// eqs. (9)-(10) at path variable theta for position (x, y); gamma_p's rate comes from the exact
/// curvature (x' y'' - y' x'') / |p'|^2.
inline PathFrame path_frame(const Path& path, double theta, double x, double y) {
  const PathPoint p = evaluate(path, theta);
  PathFrame f;
  const double speed2 = p.dx * p.dx + p.dy * p.dy;
  f.path_speed = std::sqrt(speed2);
  if (!(f.path_speed > kMinPathSpeed)) {  // degenerate tangent: keep the frame finite
    f.path_speed = kMinPathSpeed;
    f.gamma_p = 0.0;
    f.dgamma_dtheta = 0.0;
  } else {
    f.gamma_p = std::atan2(p.dy, p.dx);  // eq. (9)
    f.dgamma_dtheta = (p.dx * p.ddy - p.dy * p.ddx) / speed2;
  }
  // cos and sin of gamma_p straight from the unit tangent: no trigonometric call.
  const bool degenerate = f.path_speed == kMinPathSpeed;
  const double c = degenerate ? 1.0 : p.dx / f.path_speed;
  const double s = degenerate ? 0.0 : p.dy / f.path_speed;
  const double ex = x - p.x, ey = y - p.y;
  f.x_e = ex * c + ey * s;   // eq. (10)
  f.y_e = -ex * s + ey * c;  // eq. (10)
  return f;
}

/// Path-variable update law, eq. (19): theta_dot = (U cos(psi - gamma_p) + k_s x_e) / |p'|.
inline double path_variable_rate(const PathFrame& f, double U, double psi, double k_s) {
  return (U * std::cos(psi - f.gamma_p) + k_s * f.x_e) / f.path_speed;
}

}  // namespace coxswain
