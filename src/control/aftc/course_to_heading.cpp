#include "coxswain/control/aftc/course_to_heading.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "coxswain/core/math.hpp"

namespace coxswain {

const char* sideslip_compensation_name(SideslipCompensation s) {
  switch (s) {
    case SideslipCompensation::on:
      return "on";
    case SideslipCompensation::off:
      return "off";
    case SideslipCompensation::model:
      return "model";
    default:
      return "auto";
  }
}

SideslipCompensation parse_sideslip_compensation(const std::string& name) {
  if (name == "auto") return SideslipCompensation::automatic;
  if (name == "on" || name == "true") return SideslipCompensation::on;
  if (name == "off" || name == "false") return SideslipCompensation::off;
  if (name == "model") return SideslipCompensation::model;
  throw std::invalid_argument(
      "sideslip_compensation must be one of: auto, on, off, true, false, model (got '" + name +
      "')");
}

CourseToHeading::Config CourseToHeading::resolve(const CourseToHeadingParams& p, double Delta,
                                                 RuleContext& rc) {
  Config c;
  RuleLog& log = rc.log;
  switch (p.sideslip_compensation) {
    case SideslipCompensation::automatic:
      // A course that first turns the wrong way takes its sideslip from the model on the path's
      // curvature: the measured one carries the wrong-way answer straight back into psi_d
      // (docs/equations.md, "Wrong-way course").
      c.mode = !rc.robust ? Mode::off : rc.course.zero > 0.0 ? Mode::model : Mode::measured;
      log.note("sideslip_compensation",
               rc.robust ? "robust: model where the course turns the wrong way first, else on"
                         : "paper: off");
      break;
    case SideslipCompensation::on:
      c.mode = Mode::measured;
      log.note("sideslip_compensation", "given");
      break;
    case SideslipCompensation::off:
      c.mode = Mode::off;
      log.note("sideslip_compensation", "given");
      break;
    case SideslipCompensation::model:
      c.mode = Mode::model;
      log.note("sideslip_compensation", "given");
      break;
  }
  const bool model = c.mode == Mode::model;
  const double u_d = rc.u_d;
  if (rc.robust) {
    // The measured sideslip low-passed with its corner at 10 u_d / Delta, about the yaw-rate
    // loop's bandwidth: sideslip changing at the guidance's pace is compensated, the heading
    // loop's own fast sway is not fed back into psi_d. With the model's compensation
    // 0.2 Delta / u_d, 0.6 / z with the rule's Delta: the compensation, which the side force
    // enters, then changes no faster than the zero allows; no slower, since a first-order low
    // pass behind a preview flattens the turn's sideslip by T_beta^2 / 2 beta'' beyond the
    // delay the preview takes back (docs/equations.md, "Wrong-way course", (4)). With noisy
    // measurements the measured sideslip atan(v / u) of the estimate carries the velocity's
    // noise into psi_d, which TD3 differentiates twice: 0.2 Delta / u_d as well, the corner
    // halved (docs/decisions/2026-12-25-noisy-sideslip-and-command.md).
    const bool noisy = rc.ctx.measurement_noise.any();
    const bool slow = model || noisy;
    c.filter_time =
        log.derive("sideslip_filter_time", p.sideslip_filter_time, (slow ? 0.2 : 0.1) * Delta / u_d,
                   model   ? "0.2 Delta / u_d (model)"
                   : noisy ? "0.2 Delta / u_d (noisy sensors)"
                           : "0.1 Delta / u_d");
    // Read ahead by the filter's time constant, which takes back the low pass's delay, plus
    // 0.15 Delta / u_d (0.45 / z), the zero's lead (docs/equations.md, "Wrong-way course", (5)).
    c.preview_time =
        log.derive("sideslip_preview_time", p.sideslip_preview_time,
                   model ? c.filter_time + 0.15 * Delta / u_d : 0.0,
                   model ? "sideslip_filter_time + 0.15 Delta / u_d (model)" : "0 (no model)");
  } else {
    c.filter_time = log.derive("sideslip_filter_time", p.sideslip_filter_time, 0.0, "paper: 0");
    c.preview_time = log.derive("sideslip_preview_time", p.sideslip_preview_time, 0.0, "paper: 0");
  }
  return c;
}

CourseToHeadingParams CourseToHeading::params_of(const Config& c) {
  const SideslipCompensation mode = c.mode == Mode::model      ? SideslipCompensation::model
                                    : c.mode == Mode::measured ? SideslipCompensation::on
                                                               : SideslipCompensation::off;
  return {mode, c.filter_time, c.preview_time};
}

CourseToHeading::CourseToHeading(const Config& c, const ControllerContext& ctx, double beta_max)
    : c_(c),
      path_(ctx.path),
      nominal_(ctx.nominal),
      terms_(ctx.nominal_terms),
      extra_(ctx.nominal_terms.extra_damping()),
      speed_floor_(0.5 * ctx.u_d),
      beta_max_(beta_max) {
  if (!(c_.filter_time >= 0.0) || !std::isfinite(c_.filter_time))
    throw std::invalid_argument("sideslip_filter_time must be a finite number >= 0");
  if (!(c_.preview_time >= 0.0) || !std::isfinite(c_.preview_time))
    throw std::invalid_argument("sideslip_preview_time must be a finite number >= 0");
  tan_beta_max_ = std::tan(beta_max_ > 0.0 ? beta_max_ : 1.0);
  if (std::holds_alternative<StraightLine>(path_) || std::holds_alternative<CirclePath>(path_))
    fixed_curvature_ = curvature_at(path_, 0.0);
  filtered_ = c_.filter_time > 0.0;
  if (filtered_) filter_a_ = 1.0 - std::exp(-ctx.control_period / c_.filter_time);
}

}  // namespace coxswain
