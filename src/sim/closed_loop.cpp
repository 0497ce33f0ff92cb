#include "coxswain/sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>

#include "coxswain/core/math.hpp"

namespace coxswain {

long LoopConfig::periods() const { return std::lround(duration / control_period); }

const std::vector<std::string>& base_columns() {
  static const std::vector<std::string> cols = {
      "t",     "x",         "y",         "psi",   "u",     "v",   "r",   "x_e",
      "y_e",   "psi_d",     "theta",     "tau_u_cmd", "tau_r_cmd", "tau_u", "tau_r", "d_u",
      "d_v",   "d_r",       "beta",      "fault", "x_p", "y_p"};
  return cols;
}

std::vector<std::string> record_columns(const Controller& c, const RunMonitor* monitor) {
  std::vector<std::string> cols = base_columns();
  for (const auto& n : c.signal_names()) cols.push_back(n);
  if (monitor) cols.emplace_back(monitor->column_name());
  return cols;
}

std::size_t record_capacity(const LoopConfig& cfg) {
  return static_cast<std::size_t>(cfg.periods() / std::max(1, cfg.record_every)) + 2;
}

namespace {

bool finite_state(const VesselState& s) {
  return std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.psi) && std::isfinite(s.u) &&
         std::isfinite(s.v) && std::isfinite(s.r);
}

const char* out_of_bounds(const VesselState& s, const DivergenceBounds& b) {
  if (!finite_state(s)) return "state is not finite";
  if (std::abs(s.x) > b.max_position || std::abs(s.y) > b.max_position)
    return "position beyond bounds.max_position";
  if (std::abs(s.u) > b.max_speed || std::abs(s.v) > b.max_speed)
    return "speed beyond bounds.max_speed";
  if (std::abs(s.r) > b.max_yaw_rate) return "yaw rate beyond bounds.max_yaw_rate";
  return nullptr;
}

}  // namespace

RunResult simulate(const LoopConfig& cfg, const PlantTruth& truth, const VesselState& initial,
                   Controller& controller, Recorder* recorder, RunMonitor* monitor) {
  RunResult result;
  const double h = cfg.control_period;
  const long n = cfg.periods();
  MetricsAccumulator metrics(cfg.metrics, h);
  VesselState s = initial;
  s.psi = wrap_to_pi(s.psi);
  const auto signals = controller.signal_values();
  const std::size_t n_base = base_columns().size();
  MonitorSummary mon;

  controller.reset(Measurement{0.0, s.x, s.y, s.psi, s.u, s.v, s.r});
  for (long k = 0; k <= n; ++k) {
    const double t = k * h;  // exact multiples: no drift over long runs
    const Measurement meas{t, s.x, s.y, s.psi, s.u, s.v, s.r};
    const Wrench cmd = controller.update(meas);
    const Wrench applied = saturate(cmd, truth.limits);  // eq. (6)
    const GuidanceOutput& g = controller.guidance();
    metrics.add(t, g.x_e, g.y_e, cmd, applied);
    result.fault_periods += controller.fault();
    double v_mon = 0.0;
    if (monitor) {
      v_mon = monitor->evaluate(t, s, controller, truth);
      if (k == 0) mon.initial = v_mon;
      mon.finite = mon.finite && std::isfinite(v_mon);
      mon.max = std::max(mon.max, v_mon);
      if (2 * k >= n) mon.max_last_half = std::max(mon.max_last_half, v_mon);
      mon.final = v_mon;
    }
    if (recorder && k % cfg.record_every == 0) {
      const BodyForce d = truth.disturbance(t);
      const PathPoint p = evaluate(controller.context().path, g.theta);
      double* row = recorder->next_row();
      const double base[] = {t,       s.x,         s.y,         s.psi,  s.u,  s.v,
                             s.r,     g.x_e,       g.y_e,       g.psi_d, g.theta,
                             cmd.tau_u, cmd.tau_r, applied.tau_u, applied.tau_r,
                             d.u,     d.v,         d.r,         std::atan2(s.v, s.u),
                             controller.fault() ? 1.0 : 0.0, p.x, p.y};
      std::copy(std::begin(base), std::end(base), row);
      std::copy(signals.begin(), signals.end(), row + n_base);
      if (monitor) row[n_base + signals.size()] = v_mon;
    }
    result.t_end = t;
    result.final_state = s;
    if (k == n) break;
    VesselState next = integrate_plant(truth, cfg.integrator, cfg.substeps, t, s, applied, h);
    next.psi = wrap_to_pi(next.psi);
    if (const char* why = out_of_bounds(next, cfg.bounds)) {
      result.status = RunStatus::diverged;
      result.reason = why;
      break;
    }
    s = next;
  }
  if (recorder) recorder->flush();
  result.metrics = metrics.result();
  if (monitor) result.monitor = mon;
  return result;
}

}  // namespace coxswain
