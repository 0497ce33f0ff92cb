#include "coxswain/control/aftc/side_force_channel.hpp"

#include <cmath>

#include "coxswain/vessel/maneuvering_model.hpp"

namespace coxswain {
namespace {

// The level the tone rides on averaged over this many frequency windows (docs/equations.md,
// "Side-force shaping").
constexpr double kLevelTimes = 3.0;

}  // namespace

SideForceChannel::Config SideForceChannel::resolve(const SideForceChannelParams& p,
                                                   bool model_sideslip, double c, double k_r,
                                                   double k_psi, RuleContext& rc) {
  Config out;
  RuleLog& log = rc.log;
  if (rc.robust) {
    // As fast as the heading loop allows: with the observer cancelling the dynamics, psi_tilde
    // obeys m33 s^2 + (k_r + m33 k_psi) s + (c + k_r k_psi) = 0 (eqs. 37-38, 54), natural
    // frequency omega_h; tau = 2.5 / omega_h passes 14 % at omega_h (the side force carries the
    // heading loop's motion through the model's deviation; faster, it closes a limit cycle
    // there: 2.5 chosen from the battery, docs/field.md).
    const double omega_h = std::sqrt((c + k_r * k_psi) / rc.ctx.nominal.m33);  // rad/s
    out.filter_time = log.derive(
        "side_force_filter_time", p.side_force_filter_time, model_sideslip ? 2.5 / omega_h : 0.0,
        model_sideslip ? "2.5 / omega_h (model)" : "0 (no model sideslip)");
    // The frequency averaged over 1 / z, about the time the zero takes to act: a sinusoid's
    // estimate needs no longer (it does not ripple), a transient's is forgotten then. With noisy
    // measurements no shaping: the side force then carries the velocity estimate's error, which
    // the shaping's gain and lead pass on to psi_d as if it were a tone; its unshaped compensation
    // holds more cases (docs/decisions/2026-12-25-no-shaping-with-noisy-sensors.md).
    const bool zero = model_sideslip && out.filter_time > 0.0 && rc.course.zero > 0.0;
    const bool noisy = rc.ctx.measurement_noise.any();
    const bool shaped = zero && !noisy;
    out.frequency_time = log.derive("side_force_frequency_time", p.side_force_frequency_time,
                                    shaped ? 1.0 / rc.course.zero : 0.0,
                                    shaped  ? "1 / z (the course's zero)"
                                    : !zero ? "0 (no zero)"
                                            : "0 (noisy sensors)");
  } else {
    out.filter_time =
        log.derive("side_force_filter_time", p.side_force_filter_time, 0.0, "paper: 0");
    out.frequency_time =
        log.derive("side_force_frequency_time", p.side_force_frequency_time, 0.0, "paper: 0");
  }
  // On in the robust profile (it acts only where the shaping does: a course with a zero); it
  // answers the full CyberShip II's last sine cases (docs/equations.md, "Side-force shaping").
  out.turn_zero = log.derive("shaping_turn_zero", p.shaping_turn_zero, rc.robust,
                             rc.robust ? "robust: on" : "paper: off");
  return out;
}

SideForceChannelParams SideForceChannel::params_of(const Config& c) {
  return {c.filter_time, c.frequency_time, c.turn_zero ? Switch::on : Switch::off};
}

SideForceChannel::SideForceChannel(const Config& c, const ControllerContext& ctx, bool active,
                                   double T_beta)
    : c_(c),
      active_(active),
      nominal_(ctx.nominal),
      terms_(ctx.nominal_terms),
      extra_(ctx.nominal_terms.extra_damping()),
      T_beta_(T_beta),
      filtered_(active && c.filter_time > 0.0),
      filter_(c.filter_time > 0.0 ? c.filter_time : 1.0, ctx.control_period) {
  if (filtered_ && c_.frequency_time > 0.0) {
    // The shaping's zero at the speed the rules are for; the estimator's low pass at 3 z (the
    // heading loop's own motion, several times faster, kept out of the estimate; a sinusoid's
    // frequency is that of any linear filter's output).
    const double tau = c_.filter_time;
    const double zero = course_response(ctx.nominal, ctx.nominal_terms, ctx.u_d).zero;
    shaping_ = side_force_shaping(zero, tau, T_beta_);
    const double prefilter = zero > 0.0 ? 1.0 / (3.0 * zero) : tau;
    frequency_.emplace(prefilter, c_.frequency_time, kLevelTimes * c_.frequency_time,
                       ctx.control_period);
    turn_zero_ = c_.turn_zero && zero > 0.0;
  }
}

void SideForceChannel::reset() {
  filter_.set_state({});  // started by the first update's estimate
  if (frequency_) frequency_->set_state({});
  yaw_moment_ = 0.0;
}

void SideForceChannel::set_state(const State& s) {
  filter_.set_state(s.filter);
  if (frequency_) frequency_->set_state(s.frequency);
  yaw_moment_ = s.yaw_moment;
}

}  // namespace coxswain
