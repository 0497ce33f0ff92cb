#include "coxswain/control/los_pid.hpp"

#include <cmath>

namespace coxswain {

LosPidController::LosPidController(ControllerContext ctx, LosPidParams params)
    : Controller(std::move(ctx)),
      params_(std::move(params)),
      guide_(ctx_.path, ctx_.route, params_.guidance),
      speed_(ctx_.path, ctx_.route, ctx_.u_d, ctx_.speed, ctx_.nominal, ctx_.limits,
             params_.guidance.reference == "waypoints") {
  const VesselParams& m = ctx_.nominal;
  // Heading: m33 psi'' + d33 psi' = tau_r. PD + I placed at s^2 + 2 zeta w s + w^2.
  const double w = params_.omega_psi;
  gains_.kp_psi = m.m33 * w * w;
  gains_.kd_psi = std::max(0.0, 2.0 * params_.zeta_psi * w * m.m33 - m.d33);
  gains_.ki_psi = gains_.kp_psi * params_.integral_psi * w;
  // Surge: m11 u' + d11 u = tau_u. P places the pole at -omega_u, with d11 u_d as feedforward.
  gains_.kp_u = std::max(0.0, m.m11 * params_.omega_u - m.d11);
  gains_.ki_u = m.m11 * params_.omega_u * params_.integral_u * params_.omega_u;
  declare_signals({"int_psi", "int_u"});
  if (const char* name = guide_.estimate_name()) declare_signals({name});
}

void LosPidController::reset(const Measurement& m) {
  // A non-finite first position would make theta NaN for good: the guidance starts from the path
  // point nearest to the origin instead (as AFTC does) and the fault flag is raised; the first
  // finite update takes over.
  fault_ = !(std::isfinite(m.x) && std::isfinite(m.y));
  guide_.reset(m);
  int_psi_ = 0.0;
  int_u_ = 0.0;
  guidance_.u_d = speed_.at(guide_.arc()).u_d;
  guidance_.leg = guide_.legs() ? guide_.state().leg : speed_.leg_at(guide_.arc());
}

Wrench LosPidController::update(const Measurement& m) {
  if (reject_nonfinite(m)) return safe_command();
  const double h = ctx_.control_period;
  // u_d at the path variable the period starts from (it sets a speed-dependent look-ahead).
  const SpeedCommand sp = speed_.at(guide_.arc());
  const double u_d = sp.u_d;
  const GuidanceStep g = guide_.evaluate(m, u_d);  // the guidance room's law
  const double psi_d = g.psi_d;
  const double u_d_dot = sp.du_ds * g.theta_dot;  // theta is arc length on a waypoint path

  const double e_psi = wrap_to_pi(m.psi - psi_d);
  const double e_u = m.u - u_d;
  const ActuatorLimits& lim = ctx_.limits;
  const double tau_r_free = -gains_.kp_psi * e_psi - gains_.kd_psi * m.r;
  // Feedforward d11 u_d + m11 u_d' of the nominal surge model m11 u' + d11 u = tau_u.
  double tau_u_free = ctx_.nominal.d11 * u_d - gains_.kp_u * e_u;
  if (u_d_dot != 0.0) tau_u_free += ctx_.nominal.m11 * u_d_dot;
  Wrench cmd{tau_u_free - gains_.ki_u * int_u_, tau_r_free - gains_.ki_psi * int_psi_};

  // Anti-windup by conditional integration: integrate only while the command is inside the
  // limits, or when the error drives it back inside.
  double int_psi = int_psi_, int_u = int_u_;
  bool r_high = cmd.tau_r >= lim.tau_r_max, r_low = cmd.tau_r <= lim.tau_r_min;
  bool u_high = cmd.tau_u >= lim.tau_u_max, u_low = cmd.tau_u <= lim.tau_u_min;
  if (ctx_.thrusters) {  // the achievable set: an axis is limited where it cuts the command
    const Wrench a = ctx_.achievable(cmd);
    r_high = a.tau_r < cmd.tau_r;
    r_low = a.tau_r > cmd.tau_r;
    u_high = a.tau_u < cmd.tau_u;
    u_low = a.tau_u > cmd.tau_u;
  }
  if (!(r_high && e_psi < 0.0) && !(r_low && e_psi > 0.0)) int_psi += h * e_psi;
  if (!(u_high && e_u < 0.0) && !(u_low && e_u > 0.0)) int_u += h * e_u;
  const GuidanceState next = guide_.next_state(g, h);

  // Guard: an absurd finite measurement (or non-finite path geometry) can overflow the law; then
  // keep the states, raise the fault flag and return the safe command, as AFTC and ANNC do.
  if (!(std::isfinite(cmd.tau_u) && std::isfinite(cmd.tau_r) && std::isfinite(int_psi) &&
        std::isfinite(int_u) && std::isfinite(next.theta) && std::isfinite(next.estimate) &&
        std::isfinite(next.psi_d_unwrapped) && std::isfinite(g.x_e) && std::isfinite(g.y_e) &&
        std::isfinite(psi_d))) {
    fault_ = true;
    return safe_command();
  }
  int_psi_ = int_psi;
  int_u_ = int_u;
  guide_.set_state(next);
  guidance_ = {g.theta, g.x_e, g.y_e, psi_d, guide_.legs() ? g.leg : speed_.leg_at(g.theta), u_d};
  signals()[0] = int_psi_;
  signals()[1] = int_u_;
  if (guide_.estimate_name()) signals()[2] = g.estimate;
  return cmd;
}

}  // namespace coxswain
