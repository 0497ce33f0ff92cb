#include "coxswain/control/controller.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace coxswain {

std::string context_problem(const ControllerContext& c) {
  char got[64];
  const auto bad = [&](const char* field, const char* expected, double x) {
    std::snprintf(got, sizeof got, "%.6g", x);
    return std::string("context.") + field + " must be " + expected + " (got " + got + ")";
  };
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!(positive(c.control_period) && c.control_period < 10.0))
    return bad("control_period", "a finite number in (0, 10) s", c.control_period);
  if (!positive(c.u_d)) return bad("u_d", "a finite number > 0 (m/s)", c.u_d);
  const std::pair<const char*, double> model[] = {
      {"nominal.m11", c.nominal.m11}, {"nominal.m22", c.nominal.m22},
      {"nominal.m33", c.nominal.m33}, {"nominal.d11", c.nominal.d11},
      {"nominal.d22", c.nominal.d22}, {"nominal.d33", c.nominal.d33}};
  for (const auto& [field, x] : model)
    if (!positive(x)) return bad(field, "a finite number > 0", x);
  const ActuatorLimits& l = c.limits;
  for (const auto& [field, x] :
       {std::pair{"limits.tau_u_min", l.tau_u_min}, std::pair{"limits.tau_u_max", l.tau_u_max},
        std::pair{"limits.tau_r_min", l.tau_r_min}, std::pair{"limits.tau_r_max", l.tau_r_max}})
    if (!std::isfinite(x)) return bad(field, "a finite number", x);
  if (!(l.tau_u_min < l.tau_u_max))
    return bad("limits.tau_u_min", "< limits.tau_u_max", l.tau_u_min);
  if (!(l.tau_r_min < l.tau_r_max))
    return bad("limits.tau_r_min", "< limits.tau_r_max", l.tau_r_min);
  if (!(std::isfinite(c.vessel_length) && c.vessel_length >= 0.0))
    return bad("vessel_length", "a finite number >= 0 (m; 0: not known)", c.vessel_length);
  const MeasurementNoise& n = c.measurement_noise;
  for (const auto& [field, x] : {std::pair{"measurement_noise.position", n.position},
                                 std::pair{"measurement_noise.heading", n.heading},
                                 std::pair{"measurement_noise.velocity", n.velocity},
                                 std::pair{"measurement_noise.yaw_rate", n.yaw_rate}})
    if (!(std::isfinite(x) && x >= 0.0)) return bad(field, "a finite number >= 0", x);
  return "";
}

void check_context(const ControllerContext& ctx) {
  if (const std::string p = context_problem(ctx); !p.empty()) throw std::invalid_argument(p);
}

Wrench Controller::safe_command() const {
  return ctx_.achievable(Wrench{0.0, 0.0});
}

}  // namespace coxswain
