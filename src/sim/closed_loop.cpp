#include "coxswain/sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "coxswain/core/math.hpp"
#include "coxswain/guidance/path_frame.hpp"
#include "coxswain/sim/record_envelope.hpp"
#include "coxswain/vessel/otter_steady_state.hpp"

namespace coxswain {

const char* run_status_name(RunStatus status) {
  switch (status) {
    case RunStatus::ok:
      return "ok";
    case RunStatus::diverged:
      return "diverged";
    case RunStatus::faulted:
      return "faulted";
    case RunStatus::mission_complete:
      return "mission_complete";
    case RunStatus::mission_incomplete:
      return "mission_incomplete";
  }
  return "?";
}

bool controlled(RunStatus status) {
  return status == RunStatus::ok || status == RunStatus::mission_complete ||
         status == RunStatus::mission_incomplete;
}

long LoopConfig::periods() const {
  return std::lround(duration / control_period);
}

const std::vector<std::string>& base_columns() {
  static const std::vector<std::string> cols = {
      "t",     "x",         "y",         "psi",      "u",         "v",         "r",
      "x_e",   "y_e",       "psi_d",     "theta",    "tau_u_cmd", "tau_r_cmd", "tau_u",
      "tau_r", "d_u",       "d_v",       "d_r",      "beta",      "fault",     "x_p",
      "y_p",   "d_u_total", "d_v_total", "d_r_total"};
  return cols;
}

const std::vector<std::string>& current_columns() {
  static const std::vector<std::string> cols = {"current_speed", "current_direction"};
  return cols;
}

const std::vector<std::string>& wind_columns() {
  static const std::vector<std::string> cols = {"wind_speed", "wind_X", "wind_Y", "wind_N"};
  return cols;
}

const std::vector<std::string>& wave_columns() {
  static const std::vector<std::string> cols = {"wave_elevation", "drift_X", "drift_Y",
                                                "x_wf",           "y_wf",    "psi_wf"};
  return cols;
}

const std::vector<std::string>& otter_columns() {
  static const std::vector<std::string> cols = {"z",      "phi", "theta_pitch", "n1_cmd",
                                                "n2_cmd", "n1",  "n2"};
  return cols;
}

const std::vector<std::string>& navigation_columns() {
  static const std::vector<std::string> cols = {
      "x_est",       "y_est",       "psi_est",     "u_est",         "v_est",
      "r_est",       "x_est_error", "y_est_error", "psi_est_error", "u_est_error",
      "v_est_error", "r_est_error", "x_est_sd",    "y_est_sd",      "psi_est_sd"};
  return cols;
}

std::vector<std::string> record_columns(const Controller& c, const RunMonitor* monitor,
                                        const LoopConfig* cfg, const PlantTruth* truth) {
  std::vector<std::string> cols = base_columns();
  for (const auto& n : c.signal_names()) cols.push_back(n);
  if (monitor) cols.emplace_back(monitor->column_name());
  if (cfg && cfg->sensors.enabled) {
    for (const auto& n : SensorModel::column_names()) cols.push_back(n);
    cols.insert(cols.end(), {"x_e_meas", "y_e_meas"});  // the controller's own errors
  }
  if (cfg && cfg->navigation.enabled)
    for (const auto& n : navigation_columns()) cols.push_back(n);
  if (std::holds_alternative<PolylinePath>(c.context().path))
    cols.insert(cols.end(), {"leg", "u_d"});
  if (cfg && cfg->geodetic) cols.insert(cols.end(), {"lat", "lon"});
  if (truth && truth->otter)
    for (const auto& n : otter_columns()) cols.push_back(n);
  if (truth && truth->current.active())
    for (const auto& n : current_columns()) cols.push_back(n);
  if (truth && truth->wind.active())
    for (const auto& n : wind_columns()) cols.push_back(n);
  if (truth && truth->waves.active())
    for (const auto& n : wave_columns()) cols.push_back(n);
  if (cfg && cfg->record_every > 1) {  // a decimated record: each row's window envelope
    std::vector<std::string> q = enveloped_inputs();
    q.insert(q.end(), c.signal_names().begin(), c.signal_names().end());
    for (auto& n : envelope_columns(q)) cols.push_back(std::move(n));
  }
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

/// The metrics' settings for this loop: a run that may end at its last waypoint (path.end stop)
/// takes its tail over the run as it ended.
MetricsConfig metrics_config(const LoopConfig& cfg, const Controller& c) {
  MetricsConfig m = cfg.metrics;
  if (c.context().route.stop_at_end && std::holds_alternative<PolylinePath>(c.context().path))
    m.tail_ring = (cfg.periods() + 1) / 5 + 2;
  return m;
}

}  // namespace

ClosedLoop::ClosedLoop(const LoopConfig& cfg, const PlantTruth& truth, const VesselState& initial,
                       Controller& controller, Recorder* recorder, RunMonitor* monitor)
    : cfg_(cfg),
      truth_(truth),
      controller_(controller),
      recorder_(recorder),
      monitor_(monitor),
      metrics_(metrics_config(cfg, controller), cfg.control_period, truth.limits),
      sensors_(cfg.sensors, cfg.control_period),
      sensor_column_(recorder && sensors_.enabled()
                         ? recorder->column_index(SensorModel::column_names().front())
                         : Recorder::npos),
      navigation_column_(recorder && cfg.navigation.enabled
                             ? recorder->column_index(navigation_columns().front())
                             : Recorder::npos),
      leg_column_(recorder ? recorder->column_index("leg") : Recorder::npos),
      geo_column_(recorder && cfg.geodetic ? recorder->column_index("lat") : Recorder::npos),
      envelope_column_(recorder ? recorder->column_index(enveloped_inputs().front() + "_min")
                                : Recorder::npos),
      state_(initial),
      otter_column_(recorder && truth.otter ? recorder->column_index(otter_columns().front())
                                            : Recorder::npos),
      current_(truth.current, cfg.control_period),
      current_column_(recorder && truth.current.active()
                          ? recorder->column_index(current_columns().front())
                          : Recorder::npos),
      wind_column_(recorder && truth.wind.active() ? recorder->column_index(wind_columns().front())
                                                   : Recorder::npos),
      wave_column_(recorder && truth.waves.active() ? recorder->column_index(wave_columns().front())
                                                    : Recorder::npos),
      n_(cfg.periods()) {
  state_.psi = wrap_to_pi(state_.psi);
  if (truth.wind.active() || truth.waves.active()) {
    weather_ = WeatherAtVessel(truth.wind, truth.wind_load, truth.waves, truth.hull,
                               cfg.control_period, state_);
    weather_on_ = true;
  }
  if (truth.twin) thrusters_ = *truth.twin;
  measured_apart_ = sensors_.enabled() || weather_on_;
  propeller_power_ = truth.otter || truth.twin;
  const ControllerContext& ctx = controller_.context();
  if (const auto* poly = std::get_if<PolylinePath>(&ctx.path);
      poly && ctx.route.acceptance_radius.size() == poly->waypoints().size())
    progress_.emplace(poly->waypoints(), ctx.route.acceptance_radius);
  if (progress_) result_.waypoints.resize(progress_->visits().size());  // finish() copies into it
  stop_at_end_ = progress_ && ctx.route.stop_at_end;
  try {  // the controllers have built the same profile; one they refused leaves u_d
    path_speed_.emplace(ctx.path, ctx.route, ctx.u_d, ctx.speed, ctx.nominal, ctx.limits);
  } catch (const std::invalid_argument&) {
    path_speed_.reset();
  }
  if (stop_at_end_) fault_ring_.assign(static_cast<std::size_t>((n_ + 1) / 5 + 2), 0);
  last_x_ = state_.x;
  last_y_ = state_.y;
  if (truth.otter) {
    // Afloat in its trim, the shafts holding the initial speed (otter_start_state()).
    thrusters_ = otter_thrusters(*truth.otter);
    otter_ = otter_start_state(*truth.otter, state_);
    n_cmd_[0] = otter_.n[0];
    n_cmd_[1] = otter_.n[1];
  }
  if (envelope_column_ != Recorder::npos) {
    const std::size_t quantities = enveloped_inputs().size() + controller.signal_names().size();
    if (envelope_column_ + 2 * quantities > recorder->columns())
      throw std::invalid_argument(
          "ClosedLoop: the recorder's envelope columns are not those of record_columns() for "
          "this controller");
    envelope_ = WindowEnvelope(quantities);
  }
  Measurement fix = sensors_.start(state_);
  if (cfg.navigation.enabled) {
    navigation_.emplace(cfg.navigation);
    navigation_->reset(fix);
    truth_ring_.resize(static_cast<std::size_t>(navigation_->horizon_periods() + 1));
    fix = navigation_->estimate();
  }
  controller_.reset(fix);
}

Measurement ClosedLoop::navigate(const Measurement& m) {
  // Each channel's new sample, stamped with the period it was taken at (period 0's are the
  // first fix, in the filter since reset()).
  if (k_ > 0) {
    if (sensors_.fresh(0))
      navigation_->add(NavigationChannel::gnss, sensors_.gnss().held_period(), m.x, m.y);
    if (sensors_.fresh(1))
      navigation_->add(NavigationChannel::heading, sensors_.heading().held_period(), m.psi);
    if (sensors_.fresh(2))
      navigation_->add(NavigationChannel::velocity, sensors_.velocity().held_period(), m.u, m.v);
    if (sensors_.fresh(3))
      navigation_->add(NavigationChannel::yaw_rate, sensors_.yaw_rate().held_period(), m.r);
    navigation_->step(last_input_);
  }
  truth_ring_[static_cast<std::size_t>(k_) % truth_ring_.size()] = state_;
  // The NEES (a Cholesky factorization of a 6 x 6 block) is sampled every 10th period: its mean
  // is a diagnostic, and the factorization would cost a tenth of the filter's period.
  constexpr long kNeesEvery = 10;
  if (k_ > 0 && navigation_->horizon_period() == k_ - navigation_->horizon_periods() &&
      navigation_->horizon_period() % kNeesEvery == 0) {
    const long hp = navigation_->horizon_period();
    nees_sum_ += navigation_->horizon_filter().nees(
        truth_ring_[static_cast<std::size_t>(hp) % truth_ring_.size()]);
    ++nees_count_;
  }
  const Measurement& e = navigation_->estimate();
  const double ex = e.x - state_.x, ey = e.y - state_.y, epsi = wrap_to_pi(e.psi - state_.psi);
  est_sq_position_ += ex * ex + ey * ey;
  est_sq_heading_ += epsi * epsi;
  return e;
}

// Inline in step(): the energy metric of every run costs no call a period.
inline double ClosedLoop::power(const VesselState& s, const Wrench& applied,
                                const double* thrust) const {
  // The surge through the water: the current's body component taken off (docs/model.md).
  const CurrentVelocity& c = current_.now();
  const double u_r = c.speed != 0.0 ? s.u - c.speed * std::cos(c.direction - s.psi) : s.u;
  if (thrust) {  // each propeller's thrust times its own speed through the water
    const double l = thrusters_.lever;  // left at y = -l (thrust[0]), right at y = +l
    return std::abs(thrust[0] * (u_r + l * s.r)) + std::abs(thrust[1] * (u_r - l * s.r));
  }
  return std::abs(applied.tau_u * u_r) + std::abs(applied.tau_r * s.r);
}

inline BodyForce ClosedLoop::disturbance_sample(int kind) {
  if (kind == 0) return d_next_;
  phasors_.step_half();
  const BodyForce d = phasors_.now();
  if (kind == 2) d_next_ = d;
  return d;
}

Measurement ClosedLoop::measure_in_weather(double t) {
  // This period's loads, held over it, and what the sensors see: the slow state plus the
  // first-order wave motion (docs/model.md, "Waves").
  const VesselState& s = state_;
  weather_.update(k_, s);
  wind_now_ = weather_.wind_load();
  drift_now_ = weather_.drift();
  env_ = {wind_now_.u + drift_now_.u, wind_now_.v + drift_now_.v, wind_now_.r + drift_now_.r};
  if (!weather_.waves()) return sensors_.measure(k_, t, s);
  wave_now_ = weather_.motion();
  const WaveMotion& w = wave_now_;
  VesselState seen = s;
  seen.x += w.x;
  seen.y += w.y;
  seen.psi = wrap_to_pi(s.psi + w.psi);
  seen.u += w.vx;  // body axes
  seen.v += w.vy;
  seen.r += w.r;
  return sensors_.measure(k_, t, seen);
}

bool ClosedLoop::step_plant_in_weather(const Wrench& applied) {
  const auto force = [this](int kind) {  // the disturbance plus this period's wind and waves
    BodyForce d = disturbance_sample(kind);
    d.u += env_.u;
    d.v += env_.v;
    d.r += env_.r;
    return d;
  };
  if (truth_.otter) return step_otter(force);
  VesselState next = integrate_plant_with(truth_, cfg_.integrator, cfg_.substeps, state_, applied,
                                          cfg_.control_period, force, current_.now());
  next.psi = wrap_to_pi(next.psi);
  return advance(next, out_of_bounds(next, cfg_.bounds));
}

bool ClosedLoop::step() {
  if (done_) return false;
  const VesselState& s = state_;
  const double t = k_ * cfg_.control_period;  // exact multiples: no drift over long runs
  const Measurement measured = weather_on_ ? measure_in_weather(t) : sensors_.measure(k_, t, s);
  const Measurement meas = navigation_ ? navigate(measured) : measured;
  const Wrench cmd = controller_.update(meas);
  Wrench applied, limited;
  double thrust[2] = {0.0, 0.0};
  if (truth_.otter) {
    // Allocation to shaft speeds (yaw priority); what acts now is the thrust of the actual,
    // lagging shaft speeds. Saturation is the command's distance from the achievable set, not
    // from the lagging thrust (which differs from any command in a transient).
    allocate_twin(thrusters_, cmd, n_cmd_);
    otter_thrust(*truth_.otter, otter_.n, thrust);
    applied = twin_wrench(thrusters_, thrust);
    limited = twin_achievable(thrusters_, cmd);
    const auto inside = [](double c, double a) {
      return std::abs(c - a) <= 1e-9 * (1.0 + std::abs(c));
    };
    if (inside(cmd.tau_u, limited.tau_u)) limited.tau_u = cmd.tau_u;  // the set's identity, to
    if (inside(cmd.tau_r, limited.tau_r)) limited.tau_r = cmd.tau_r;  // rounding (thrusters.hpp)
  } else if (truth_.twin) {
    // Two fixed propellers without shaft dynamics (the WAM-V): the command brought into their
    // achievable set by the allocation (yaw priority), the identity inside it to rounding.
    twin_thrusts(thrusters_, cmd, thrust);
    applied = limited = twin_wrench(thrusters_, thrust);
    const auto inside = [](double c, double a) {
      return std::abs(c - a) <= 1e-9 * (1.0 + std::abs(c));
    };
    if (inside(cmd.tau_u, applied.tau_u)) applied.tau_u = limited.tau_u = cmd.tau_u;
    if (inside(cmd.tau_r, applied.tau_r)) applied.tau_r = limited.tau_r = cmd.tau_r;
  } else {
    applied = limited = saturate(cmd, truth_.limits);  // eq. (6)
  }
  // The filter's input: the command as the controller's own actuators can produce it (its
  // limits, not the truth's lagging thrust).
  if (navigation_) last_input_ = controller_.context().achievable(cmd);
  const GuidanceOutput& g = controller_.guidance();
  // A controller whose guidance ran away (e.g. a path-variable gain beyond forward Euler's limit
  // drives theta to 1e300) is not following any path, although the vessel is still inside the
  // bounds: stop as diverged before such errors reach the metrics or the record.
  const double max_error = cfg_.bounds.max_position;
  if (!(std::abs(g.x_e) <= max_error && std::abs(g.y_e) <= max_error)) {  // NaN too
    result_.status = RunStatus::diverged;
    result_.reason = "tracking error x_e or y_e beyond bounds.max_position (guidance diverged)";
    result_.diverged_state = s;
    if (k_ == 0) result_.final_state = s;
    done_ = true;
    return false;
  }
  // The controller's errors are of its measured position; metrics and the record take those of
  // the true position at the controller's path variable (eq. 10), the same when both coincide.
  double x_e = g.x_e, y_e = g.y_e;
  if (measured_apart_ && (meas.x != s.x || meas.y != s.y)) [[unlikely]] {
    const PathFrame truth_frame = path_frame(controller_.context().path, g.theta, s.x, s.y);
    x_e = truth_frame.x_e;
    y_e = truth_frame.y_e;
  }
  const double u_path = path_speed_ ? path_speed_->at(g.theta).u_d : controller_.context().u_d;
  metrics_.add(t, x_e, y_e, cmd, applied, limited, s.u, u_path);
  distance_ += std::hypot(s.x - last_x_, s.y - last_y_);
  last_x_ = s.x;
  last_y_ = s.y;
  energy_ += power(s, applied, propeller_power_ ? thrust : nullptr) * cfg_.control_period;
  if (progress_) progress_->add(t, s.x, s.y, g.leg, g.theta);
  const bool fault = controller_.fault() || (navigation_ && navigation_->fault());
  if (fault) [[unlikely]] {
    if (result_.fault_periods == 0) result_.first_fault_t = t;
    ++result_.fault_periods;
    // The last fifth of the n_ + 1 periods k = 0..n_ (kFaultedTail); a run that may end at its
    // last waypoint counts its last fifth when it ends (finish()).
    if (!stop_at_end_ &&
        static_cast<double>(k_) >= (1.0 - kFaultedTail) * static_cast<double>(n_ + 1))
      ++result_.fault_periods_tail;
  }
  if (stop_at_end_) fault_ring_[static_cast<std::size_t>(k_) % fault_ring_.size()] = fault;
  double v_mon = 0.0;
  if (monitor_) {
    v_mon = monitor_->evaluate(t, s, controller_, truth_);
    if (k_ == 0) mon_.initial = v_mon;
    mon_.finite = mon_.finite && std::isfinite(v_mon);
    mon_.max = std::max(mon_.max, v_mon);
    if (2 * k_ >= n_) mon_.max_last_half = std::max(mon_.max_last_half, v_mon);
    mon_.final = v_mon;
  }
  const double inputs[] = {cmd.tau_u, cmd.tau_r, applied.tau_u, applied.tau_r};  // enveloped
  if (recorder_ && k_ % cfg_.record_every == 0) {
    const BodyForce d = truth_.disturbance(t);
    const PathPoint p = evaluate(controller_.context().path, g.theta);
    const auto signals = controller_.signal_values();
    // What an observer on the nominal model sees: d plus the deviation's force M k f (truth).
    const NominalAccel f = maneuvering_accel(truth_.params, truth_.terms, s.u, s.v, s.r);
    const BodyForce dev = deviation_force(truth_.params, truth_.terms, truth_.deviation, f);
    envelope_.close();  // the previous window, before the recorder may hand its row on
    double* row = recorder_->next_row();
    const double base[] = {t,
                           s.x,
                           s.y,
                           s.psi,
                           s.u,
                           s.v,
                           s.r,
                           x_e,
                           y_e,
                           g.psi_d,
                           g.theta,
                           cmd.tau_u,
                           cmd.tau_r,
                           applied.tau_u,
                           applied.tau_r,
                           d.u,
                           d.v,
                           d.r,
                           std::atan2(s.v, s.u),
                           controller_.fault() ? 1.0 : 0.0,
                           p.x,
                           p.y,
                           d.u + dev.u,
                           d.v + dev.v,
                           d.r + dev.r};
    std::copy(std::begin(base), std::end(base), row);
    std::copy(signals.begin(), signals.end(), row + std::size(base));
    if (monitor_) row[std::size(base) + signals.size()] = v_mon;
    if (otter_column_ != Recorder::npos) {
      const double o[] = {otter_.eta[2], otter_.eta[3], otter_.eta[4], n_cmd_[0],
                          n_cmd_[1],     otter_.n[0],   otter_.n[1]};
      std::copy(std::begin(o), std::end(o), row + otter_column_);
    }
    if (current_column_ != Recorder::npos) {
      row[current_column_] = current_.now().speed;
      row[current_column_ + 1] = current_.now().direction;
    }
    if (weather_on_) [[unlikely]] {
      if (wind_column_ != Recorder::npos) {
        const double o[] = {weather_.wind_speed(), wind_now_.u, wind_now_.v, wind_now_.r};
        std::copy(std::begin(o), std::end(o), row + wind_column_);
      }
      if (wave_column_ != Recorder::npos) {
        const WaveMotion& w = wave_now_;
        const double o[] = {w.elevation, drift_now_.u, drift_now_.v, w.x, w.y, w.psi};
        std::copy(std::begin(o), std::end(o), row + wave_column_);
      }
    }
    if (sensor_column_ != Recorder::npos) {
      const std::size_t n = SensorModel::column_names().size();
      sensors_.write_columns(row + sensor_column_);
      row[sensor_column_ + n] = g.x_e;
      row[sensor_column_ + n + 1] = g.y_e;
    }
    if (navigation_column_ != Recorder::npos) {
      const Measurement& e = meas;
      const double o[] = {e.x,
                          e.y,
                          e.psi,
                          e.u,
                          e.v,
                          e.r,
                          e.x - s.x,
                          e.y - s.y,
                          wrap_to_pi(e.psi - s.psi),
                          e.u - s.u,
                          e.v - s.v,
                          e.r - s.r,
                          navigation_->sd(NavigationEkf::kX),
                          navigation_->sd(NavigationEkf::kY),
                          navigation_->sd(NavigationEkf::kPsi)};
      std::copy(std::begin(o), std::end(o), row + navigation_column_);
    }
    if (leg_column_ != Recorder::npos) {
      row[leg_column_] = static_cast<double>(g.leg);
      row[leg_column_ + 1] = g.u_d;
    }
    if (geo_column_ != Recorder::npos) {
      const GeoPoint geo = cfg_.geodetic->to_geo({s.x, s.y});
      row[geo_column_] = geo.lat_deg;
      row[geo_column_ + 1] = geo.lon_deg;
    }
    if (envelope_column_ != Recorder::npos) envelope_.open(row + envelope_column_, inputs, signals);
  } else if (envelope_column_ != Recorder::npos) {
    envelope_.widen(inputs, controller_.signal_values());
  }
  result_.t_end = t;
  result_.final_state = s;
  result_.periods = k_ + 1;
  if (k_ == n_ || (stop_at_end_ && progress_->complete())) {
    done_ = true;  // the duration, or path.end stop and the vessel at the last waypoint
    return false;
  }
  // Phasors recomputed exactly every kPhasorResync periods: bounded drift, deterministic.
  // The value at a period's start is the previous period's end value, unless just recomputed.
  constexpr long kPhasorResync = 256;
  if (k_ % kPhasorResync == 0) {
    phasors_.reset(truth_.disturbance, t, cfg_.control_period / cfg_.substeps);
    d_next_ = phasors_.now();
  }
  if (weather_on_) [[unlikely]]
    return step_plant_in_weather(applied);
  auto disturbance = [this](int kind) { return disturbance_sample(kind); };
  if (truth_.otter) return step_otter(disturbance);
  VesselState next = integrate_plant_with(truth_, cfg_.integrator, cfg_.substeps, s, applied,
                                          cfg_.control_period, disturbance, current_.now());
  next.psi = wrap_to_pi(next.psi);
  return advance(next, out_of_bounds(next, cfg_.bounds));
}

bool ClosedLoop::advance(const VesselState& next, const char* why) {
  if (why) {
    result_.status = RunStatus::diverged;
    result_.reason = why;
    result_.diverged_state = next;
    done_ = true;
    return false;
  }
  state_ = next;
  current_.advance();  // the current of the next period
  ++k_;
  return true;
}

template <class Force>
bool ClosedLoop::step_otter(Force&& force) {
  const double dt = cfg_.control_period / cfg_.substeps;
  BodyForce b[3] = {force(0), {}, {}};  // a step's start, middle and end
  for (int i = 0; i < cfg_.substeps; ++i) {
    b[1] = force(1);
    b[2] = force(2);
    otter_ = otter_rk4_step(*truth_.otter, otter_, n_cmd_, current_.now(), dt, b);
    b[0] = b[2];
  }
  otter_.eta[5] = wrap_to_pi(otter_.eta[5]);
  VesselState next = horizontal(otter_);
  bool finite = true;
  for (double x : otter_.eta) finite = finite && std::isfinite(x);
  for (double x : otter_.nu) finite = finite && std::isfinite(x);
  return advance(next, finite ? out_of_bounds(next, cfg_.bounds) : "state is not finite");
}

RunResult ClosedLoop::finish() {
  envelope_.close();
  if (recorder_) recorder_->flush();
  result_.metrics = metrics_.result();
  if (stop_at_end_) {  // the faults in the last fifth of the periods the run had
    const long first = static_cast<long>(
        std::ceil((1.0 - kFaultedTail) * static_cast<double>(result_.periods) - 1e-9));
    const long cap = static_cast<long>(fault_ring_.size());
    for (long k = std::max(first, result_.periods - cap); k < result_.periods; ++k)
      result_.fault_periods_tail += fault_ring_[static_cast<std::size_t>(k % cap)];
  }
  result_.metrics.distance_sailed = distance_;
  result_.metrics.energy = energy_;
  if (progress_) {
    const auto& v = progress_->visits();
    long reached = 0;
    for (const auto& w : v) reached += w.reached;
    result_.mission_complete = progress_->complete();
    if (result_.mission_complete) result_.mission_time = v.back().t;
    result_.metrics.mission_completed = result_.mission_complete ? 1.0 : 0.0;
    result_.metrics.mission_time = result_.mission_time;
    result_.metrics.waypoints_reached = static_cast<double>(reached);
    result_.metrics.waypoints_missed = static_cast<double>(static_cast<long>(v.size()) - reached);
    if (stop_at_end_ && result_.status == RunStatus::ok)
      result_.status =
          result_.mission_complete ? RunStatus::mission_complete : RunStatus::mission_incomplete;
  }
  // Faulted: the run ended, but the controller did not control it (RunStatus).
  if (controlled(result_.status) &&
      (result_.fault_periods_tail > 0 || static_cast<double>(result_.fault_periods) >
                                             kFaultedShare * static_cast<double>(result_.periods)))
    result_.status = RunStatus::faulted;
  if (monitor_) result_.monitor = mon_;
  if (sensors_.enabled()) result_.sensors = sensors_.stats();
  if (navigation_) {
    result_.navigation = navigation_->stats();
    const double n = static_cast<double>(std::max(1L, result_.periods));
    result_.metrics.est_rms_position = std::sqrt(est_sq_position_ / n);
    result_.metrics.est_rms_heading = std::sqrt(est_sq_heading_ / n) * 180.0 / kPi;
    result_.metrics.est_rejected = static_cast<double>(navigation_->stats().rejected());
    result_.navigation_nees_mean = nees_sum_ / static_cast<double>(std::max(1L, nees_count_));
  }
  if (progress_) {
    const auto& v = progress_->visits();
    std::copy(v.begin(), v.end(), result_.waypoints.begin());
  }
  return std::move(result_);  // no copy of the waypoint list: finish() ends the run
}

RunResult simulate(const LoopConfig& cfg, const PlantTruth& truth, const VesselState& initial,
                   Controller& controller, Recorder* recorder, RunMonitor* monitor) {
  ClosedLoop loop(cfg, truth, initial, controller, recorder, monitor);
  while (loop.step()) {
  }
  return loop.finish();
}

}  // namespace coxswain
