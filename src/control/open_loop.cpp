#include "coxswain/control/open_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "coxswain/guidance/path_frame.hpp"

namespace coxswain {

OpenLoopController::OpenLoopController(ControllerContext ctx, OpenLoopParams params)
    : Controller(std::move(ctx)), params_(params) {
  if (params_.propellers && !ctx_.thrusters)
    throw std::invalid_argument(
        "n1, n2 (shaft speeds) need a vessel with twin propellers (the otter preset); give "
        "tau_u, tau_r instead");
  if (params_.propellers) declare_signals({"n1_sched", "n2_sched"});
}

namespace {

/// The path variable of the nearest point, followed from the previous one: exact on lines and
/// circles, Newton steps on (p - q) . p' = 0 on the others (a whole-path search each period would
/// cost a few thousand evaluations).
double follow_theta(const Path& path, double x, double y, double theta) {
  if (std::holds_alternative<StraightLine>(path) || std::holds_alternative<CirclePath>(path))
    return initial_theta(path, x, y);
  const auto* poly = std::get_if<PolylinePath>(&path);
  for (int k = 0; k < 8; ++k) {
    const PathPoint p = evaluate(path, theta);
    const double ex = p.x - x, ey = p.y - y;
    const double dg = p.dx * p.dx + p.dy * p.dy + ex * p.ddx + ey * p.ddy;
    if (!(dg > 1e-12)) break;
    double next = theta - (ex * p.dx + ey * p.dy) / dg;
    if (poly) next = std::clamp(next, 0.0, poly->length());
    if (std::abs(next - theta) < 1e-12) break;
    theta = next;
  }
  return theta;
}

}  // namespace

void OpenLoopController::locate(const Measurement& m, bool first) {
  // the nearest path point, for the record and the metrics (no feedback uses it)
  const double theta = first ? initial_theta(ctx_.path, m.x, m.y)
                             : follow_theta(ctx_.path, m.x, m.y, guidance_.theta);
  const PathFrame f = path_frame(ctx_.path, theta, m.x, m.y);
  const PathPoint p = evaluate(ctx_.path, theta);
  guidance_.theta = theta;
  guidance_.x_e = f.x_e;
  guidance_.y_e = f.y_e;
  guidance_.psi_d = std::atan2(p.dy, p.dx);
  guidance_.u_d = ctx_.u_d;
}

void OpenLoopController::reset(const Measurement& m) {
  fault_ = false;
  locate(m, true);
}

Wrench OpenLoopController::update(const Measurement& m) {
  if (reject_nonfinite(m)) return safe_command();
  fault_ = false;
  locate(m, false);
  if (!params_.propellers) return {params_.tau_u(m.t), params_.tau_r(m.t)};
  const TwinThrusters& t = *ctx_.thrusters;
  const double n[2] = {std::clamp(params_.n1(m.t), t.n_min, t.n_max),
                       std::clamp(params_.n2(m.t), t.n_min, t.n_max)};
  double thrust[2];
  for (int i = 0; i < 2; ++i) thrust[i] = (n[i] >= 0.0 ? t.k_pos : t.k_neg) * n[i] * std::abs(n[i]);
  signals()[0] = n[0];
  signals()[1] = n[1];
  return twin_wrench(t, thrust);
}

}  // namespace coxswain
