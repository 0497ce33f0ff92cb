#include "coxswain/experiment/run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "coxswain/core/math.hpp"
#include "coxswain/core/text.hpp"
#include "coxswain/experiment/output.hpp"
#include "coxswain/experiment/path_fit.hpp"
#include "coxswain/experiment/run_mcap.hpp"
#include "coxswain/experiment/track_export.hpp"
#include "coxswain/sim/lyapunov_monitor.hpp"

namespace coxswain {
namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

ordered_json metrics_json(const Metrics& m) {
  ordered_json j;
  for (const auto& [name, value] : metric_list(m))
    j[name] = std::isnan(value) ? ordered_json(nullptr) : ordered_json(value);
  return j;
}

/// Hands every chunk of rows to two sinks (the streamed CSV and run.mcap).
class TeeSink final : public RowSink {
 public:
  TeeSink(RowSink& a, RowSink& b) : a_(a), b_(b) {}
  void write_rows(std::span<const double> data, std::size_t columns) override {
    a_.write_rows(data, columns);
    b_.write_rows(data, columns);
  }

 private:
  RowSink &a_, &b_;
};

/// The rows' true positions and path points, for output.export: read from a recorder's rows in
/// memory, or taken from the chunks on their way to the CSV when the record streams.
class TrackKeeper final : public RowSink {
 public:
  TrackKeeper(const std::vector<std::string>& columns, std::size_t rows, RowSink* next)
      : next_(next) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i] == "x") x_ = i;
      if (columns[i] == "y") y_ = i;
      if (columns[i] == "x_p") xp_ = i;
      if (columns[i] == "y_p") yp_ = i;
    }
    track.reserve(rows);
    path.reserve(rows);
  }
  void write_rows(std::span<const double> data, std::size_t columns) override {
    for (std::size_t r = 0; r + columns <= data.size(); r += columns) {
      track.push_back({data[r + x_], data[r + y_]});
      path.push_back({data[r + xp_], data[r + yp_]});
    }
    if (next_) next_->write_rows(data, columns);
  }
  std::vector<NedPoint> track, path;

 private:
  RowSink* next_;
  std::size_t x_ = 0, y_ = 0, xp_ = 0, yp_ = 0;
};

/// The Lyapunov monitor of eq. (88) for AFTC runs (it reads the truth, the controller does not).
std::unique_ptr<RunMonitor> make_monitor(Controller& c) {
  if (auto* aftc = dynamic_cast<AftcController*>(&c))
    return std::make_unique<AftcLyapunovMonitor>(*aftc);
  return nullptr;
}

}  // namespace

std::vector<std::pair<std::string, double>> metric_list(const Metrics& m) {
  const double never = std::nan("");
  return {{"iea_xe", m.iea_xe},
          {"iea_ye", m.iea_ye},
          {"ise_ye", m.ise_ye},
          {"itae_ye", m.itae_ye},
          {"settling_time_xe", m.settling_time_xe.value_or(never)},
          {"settling_time_ye", m.settling_time_ye.value_or(never)},
          {"convergence_time_xe", m.convergence_time_xe},
          {"convergence_time_ye", m.convergence_time_ye},
          {"overshoot_ye", m.overshoot_ye},
          {"rms_ye_tail", m.rms_ye_tail},
          {"max_abs_ye_tail", m.max_abs_ye_tail},
          {"max_abs_tau_u", m.max_abs_tau_u},
          {"max_abs_tau_r", m.max_abs_tau_r},
          {"saturated_fraction_tau_u", m.saturated_fraction_tau_u},
          {"saturated_fraction_tau_r", m.saturated_fraction_tau_r},
          {"saturated_fraction_tail_tau_u", m.saturated_fraction_tail_tau_u},
          {"saturated_fraction_tail_tau_r", m.saturated_fraction_tail_tau_r},
          {"tv_tau_u", m.tv_tau_u},
          {"tv_tau_r", m.tv_tau_r},
          {"chatter_tau_u", m.chatter_tau_u},
          {"chatter_tau_r", m.chatter_tau_r},
          {"activity_tau_u", m.activity_tau_u},
          {"activity_tau_r", m.activity_tau_r},
          {"mean_u_tail", m.mean_u_tail},
          {"mean_u_d_tail", m.mean_u_d_tail},
          {"est_rms_position", m.est_rms_position},
          {"est_rms_heading", m.est_rms_heading},
          {"est_rejected", m.est_rejected},
          {"distance_sailed", m.distance_sailed},
          {"energy", m.energy},
          {"mission_completed", m.mission_completed},
          {"mission_time", m.mission_time},
          {"waypoints_reached", m.waypoints_reached},
          {"waypoints_missed", m.waypoints_missed}};
}

namespace {

/// "<what> = <value> needs h < <limit>; h = <h> s is more than half of that": the step-size
/// warning for a component whose forward-Euler step is stable only below `limit_h`.
std::string half_limit_warning(const std::string& what, double h, const std::string& limit) {
  return "control_period " + short_number(h) + " s is more than half of forward Euler's " +
         "stability limit for " + what + " (" + limit +
         "): its discrete response rings, and it is unstable from twice this h; reduce "
         "control_period or the gain";
}

}  // namespace

std::vector<std::string> step_size_warnings(const Scenario& s, const std::string& controller_type) {
  std::vector<std::string> w;
  const std::string type = controller_type.empty() ? s.controller.type : controller_type;
  const double h = s.loop.control_period, h2 = 2.0 * h;
  // Each check asks whether the component would still be stable at 2 h: if not, h is beyond half
  // of its forward-Euler limit. Where the controller already refuses h beyond half of the limit
  // (FCDO: h k < 1 against Euler's 2; ANNC filters: h <= T against 2 T) no warning is needed.
  auto path_gain = [&](const std::string& prefix, double k_s) {
    if (k_s * h2 >= 2.0)
      w.push_back(half_limit_warning(
          prefix + "k_s = " + short_number(k_s) + " 1/s (the path-variable law, eq. (19))", h,
          "k_s * h < 2; here " + short_number(k_s * h)));
  };
  if (type == "aftc") {
    // The values the controller will use: `auto` gains resolved as the constructor resolves them.
    const AftcLawConfig p = resolve_aftc_params(s.controller.aftc, controller_context(s)).law;
    if (p.differentiator == Differentiator::td) {
      if (TrackingDifferentiator3::euler_stable(p.td3, h) &&
          !TrackingDifferentiator3::euler_stable(p.td3, h2))
        w.push_back(half_limit_warning(
            "controller.aftc.iota1 = " + short_number(p.td3.iota) + " rad/s (the TD of eq. (47))",
            h, "repeated pole: iota1 * h < 2; here " + short_number(p.td3.iota * h)));
      if (TrackingDifferentiator2::euler_stable(p.td2, h) &&
          !TrackingDifferentiator2::euler_stable(p.td2, h2))
        w.push_back(half_limit_warning(
            "controller.aftc.iota2 = " + short_number(p.td2.iota) + " rad/s (the TD of eq. (48))",
            h, "repeated pole: iota2 * h < 2; here " + short_number(p.td2.iota * h)));
    }
    const auto aux = [&](const char* axis, double k1, double k0, double eps) {
      const AuxiliaryParams a{k1, p.finite_time_aux ? k0 : 0.0, eps};
      if (FiniteTimeAuxiliary::euler_stable(a, h) && !FiniteTimeAuxiliary::euler_stable(a, h2))
        w.push_back(half_limit_warning(
            std::string("the auxiliary system zeta_") + axis, h,
            std::string("h (k_zeta_") + axis + "1 + 1.5 k_zeta_" + axis + "0 / sqrt(eps_" + axis +
                ")) < 2; here " + short_number(h * (a.k1 + 1.5 * a.k0 / std::sqrt(a.eps)))));
    };
    aux("r", p.k_zeta_r1, p.k_zeta_r0, p.eps_r);
    aux("u", p.k_zeta_u1, p.k_zeta_u0, p.eps_u);
    if (p.k_beta * h2 >= 2.0)
      w.push_back(half_limit_warning("controller.aftc.k_beta = " + short_number(p.k_beta) +
                                         " 1/s (the sideslip law, eq. (18))",
                                     h, "k_beta * h < 2; here " + short_number(p.k_beta * h)));
    path_gain("controller.aftc.", p.k_s);
  } else if (type == "annc") {
    const AnncParams& p = s.controller.annc;
    if (p.adaptive_sideslip && p.k_beta * p.sigma_beta * h2 >= 2.0)
      w.push_back(half_limit_warning(
          "controller.annc.k_beta * sigma_beta = " + short_number(p.k_beta * p.sigma_beta) +
              " 1/s (the sideslip law)",
          h, "k_beta sigma_beta h < 2; here " + short_number(p.k_beta * p.sigma_beta * h)));
    path_gain("controller.annc.", p.k_s);
  }
  if (type == "los-pid")
    path_gain("controller.los_pid.guidance.", s.controller.los_pid.guidance.k_s);
  return w;
}

std::string fault_warning(const RunResult& r) {
  if (r.fault_periods == 0) return "";
  char b[320];
  std::snprintf(
      b, sizeof b,
      "the controller returned its safe command (a non-finite measurement or output) "
      "in %ld of %ld periods (%.3g %%), the first at t = %.4g s, %ld of them in the "
      "last %.0f %% of the run",
      r.fault_periods, r.periods,
      100.0 * static_cast<double>(r.fault_periods) / static_cast<double>(std::max(1L, r.periods)),
      r.first_fault_t, r.fault_periods_tail, 100.0 * kFaultedTail);
  return b;
}

std::string duration_warning(const Scenario& s) {
  const double h = s.loop.control_period, d = s.loop.duration;
  const long n = s.loop.periods();
  // A multiple within rounding (0.3 / 0.1 = 2.9999999999999996) is a multiple.
  if (std::abs(d / h - static_cast<double>(n)) <= 1e-9 * std::max(1.0, d / h)) return "";
  return "duration " + short_number(d) + " s is not a multiple of control_period " +
         short_number(h) + " s: the run covers " + std::to_string(n) +
         " periods, to t = " + short_number(static_cast<double>(n) * h) + " s";
}

void add_pre_run_warnings(const Scenario& s, const std::string& controller_type,
                          std::vector<std::string>& warnings, std::vector<std::string>& kinds) {
  for (auto& w : step_size_warnings(s, controller_type)) {
    warnings.push_back(std::move(w));
    kinds.emplace_back(kWarningStepSize);
  }
  for (auto& w : path_fit_warnings(s, controller_type)) {
    warnings.push_back(std::move(w));
    kinds.emplace_back(kWarningPathFit);
  }
  if (s.loop.navigation.enabled && !s.loop.sensors.enabled) {
    warnings.emplace_back(
        "navigation.filter: ekf without a sensors section: the filter fuses perfect measurements "
        "(the truth at every period), with the noise floors of docs/navigation.md");
    kinds.emplace_back(kWarningNavigation);
  }
  if (std::string w = duration_warning(s); !w.empty()) {
    warnings.push_back(std::move(w));
    kinds.emplace_back(kWarningDuration);
  }
}

RunResult simulate_stoppable(const LoopConfig& cfg, const PlantTruth& truth,
                             const VesselState& initial, Controller& controller, Recorder* recorder,
                             RunMonitor* monitor, const std::atomic<bool>* stop) {
  if (!stop) return simulate(cfg, truth, initial, controller, recorder, monitor);
  ClosedLoop loop(cfg, truth, initial, controller, recorder, monitor);
  while (loop.step())
    if (stop->load(std::memory_order_relaxed)) throw RunStopped();
  return loop.finish();
}

namespace {

/// The in-memory record's size (bytes) of `s` under `controller` against its cap.
void check_record_size(const Scenario& s, const std::vector<std::string>& columns) {
  // The in-memory record is allocated up front for the whole run: refuse one that cannot be
  // meant (duration 1e9 s at h = 0.01 would ask for terabytes) with a message, not bad_alloc.
  const double bytes = static_cast<double>(record_capacity(s.loop)) *
                       static_cast<double>(columns.size()) * sizeof(double);
  if (bytes > kMaxInMemoryRecordBytes)
    throw ScenarioError(
        {{s.file, 0, 0, "output.record_every",
          "the in-memory record of this run would take " + short_number(bytes / 1e9) +
              " GB (at most " + short_number(kMaxInMemoryRecordBytes / 1e9) +
              " GB): record fewer periods (a larger output.record_every) or stream the record "
              "to disk (output.stream: true with --out)"}});
}

}  // namespace

void check_run(const Scenario& s, const std::string& controller_type, bool streamed) {
  std::unique_ptr<Controller> controller = make_controller(s, controller_type);
  if (streamed) return;
  std::unique_ptr<RunMonitor> monitor = s.output.lyapunov ? make_monitor(*controller) : nullptr;
  check_record_size(s, record_columns(*controller, monitor.get(), &s.loop, &s.truth));
}

namespace {

/// A warning when the flat-earth frame misplaces the exported track by more than a metre (a
/// GNSS receiver's error): the map would show the vessel where it was not (docs/outputs.md).
std::string flat_earth_warning(const FlatEarth& frame, const std::vector<NedPoint>& track) {
  double worst = 0.0, range = 0.0;
  for (const NedPoint& p : track) {
    const GeoPoint g = frame.to_geo(p);
    if (const double e = frame.map_error(g); e > worst) {
      worst = e;
      range = std::hypot(p.x, p.y);
    }
  }
  if (!(worst > 1.0)) return "";
  return "output.export: the flat-earth frame about " + short_number(frame.origin().lat_deg) +
         ", " + short_number(frame.origin().lon_deg) +
         " deg misplaces the exported track by up to " + short_number(worst) + " m (at " +
         short_number(range / 1e3) +
         " km from the origin; the error grows with the square of the distance and with "
         "tan(latitude)): the map shows the track that far from where it was";
}

}  // namespace

RunArtifacts run_scenario(const Scenario& s, const std::string& controller_type,
                          const std::string& out_dir, const std::atomic<bool>* stop) {
  RunArtifacts run;
  std::unique_ptr<Controller> controller = make_controller(s, controller_type);
  run.controller = controller->type();
  add_pre_run_warnings(s, run.controller, run.warnings, run.warning_kinds);
  std::unique_ptr<RunMonitor> monitor = s.output.lyapunov ? make_monitor(*controller) : nullptr;
  const auto columns = record_columns(*controller, monitor.get(), &s.loop, &s.truth);
  const bool stream = s.output.stream && !out_dir.empty();
  const std::string csv_path = (fs::path(out_dir) / "timeseries.csv").string();
  if (!stream) check_record_size(s, columns);
  std::unique_ptr<AtomicFile> csv_file, mcap_file;
  std::unique_ptr<CsvSink> sink;
  std::unique_ptr<RunMcapSink> mcap;
  std::unique_ptr<TeeSink> tee;
  if (s.output.mcap && !out_dir.empty()) {
    mcap_file = std::make_unique<AtomicFile>((fs::path(out_dir) / "run.mcap").string());
    mcap = std::make_unique<RunMcapSink>(*mcap_file, columns, run_mcap_context(s));
  }
  if (stream) {
    csv_file = std::make_unique<AtomicFile>(csv_path);
    sink = std::make_unique<CsvSink>(*csv_file, columns);
    if (mcap) tee = std::make_unique<TeeSink>(*sink, *mcap);
  }
  RowSink* row_sink = tee ? static_cast<RowSink*>(tee.get()) : sink.get();
  std::unique_ptr<TrackKeeper> keeper;  // output.export: the rows' positions, kept on the way
  const bool exporting = !s.output.exports.empty();
  if (exporting && stream) {
    keeper = std::make_unique<TrackKeeper>(columns, record_capacity(s.loop), row_sink);
    row_sink = keeper.get();
  }
  run.recorder = std::make_unique<Recorder>(
      columns, stream ? s.output.stream_chunk_rows : record_capacity(s.loop), row_sink);
  run.result = simulate_stoppable(s.loop, s.truth, s.initial, *controller, run.recorder.get(),
                                  monitor.get(), stop);
  if (exporting) {
    if (!keeper) {
      keeper = std::make_unique<TrackKeeper>(columns, run.recorder->rows(), nullptr);
      keeper->write_rows(run.recorder->data(), run.recorder->columns());
    }
    run.track = std::move(keeper->track);
    run.path_points = std::move(keeper->path);
    if (std::string w = flat_earth_warning(*s.loop.geodetic, run.track); !w.empty()) {
      run.warnings.push_back(std::move(w));
      run.warning_kinds.emplace_back(kWarningFlatEarth);
    }
  }
  if (std::string w = fault_warning(run.result); !w.empty()) {
    run.warnings.push_back(std::move(w));
    run.warning_kinds.emplace_back(kWarningFaults);
  }
  if (!out_dir.empty()) {
    if (!stream) {
      csv_file = std::make_unique<AtomicFile>(csv_path);
      CsvSink whole(*csv_file, run.recorder->column_names());
      whole.write_rows(run.recorder->data(), run.recorder->columns());
      if (mcap) mcap->write_rows(run.recorder->data(), run.recorder->columns());
    }
    if (mcap) mcap->finish();
    // summary.json marks a complete run: the other files are written and flushed to disk under
    // their temporary names before anything is renamed (a full disk fails here, leaving the earlier
    // results as they were); an earlier summary.json is removed just before the new CSV replaces
    // the old, and the new one renamed in last. So a summary.json, when present, always describes
    // the timeseries.csv beside it (a kill between the two renames leaves a CSV without summary).
    std::vector<std::unique_ptr<AtomicFile>> exports;  // output.export: written with the rest
    for (const std::string& format : s.output.exports) {
      exports.push_back(std::make_unique<AtomicFile>(
          (fs::path(out_dir) / (format == "gpx" ? "track.gpx" : "track.geojson")).string()));
      exports.back()->write(format == "gpx" ? track_gpx(s, run) : track_geojson(s, run));
      exports.back()->flush();
    }
    AtomicFile summary((fs::path(out_dir) / "summary.json").string());
    summary.write(summary_json(s, run) + "\n");
    csv_file->flush();
    if (mcap_file) mcap_file->flush();
    summary.flush();
    std::error_code ec;
    fs::remove(summary.path(), ec);
    csv_file->commit();
    if (mcap_file)
      mcap_file->commit();
    else
      fs::remove(fs::path(out_dir) / "run.mcap", ec);  // an earlier run's must not stay beside
    for (auto& e : exports) e->commit();
    for (const char* format : {"geojson", "gpx"})  // an earlier run's export must not stay beside
      if (std::find(s.output.exports.begin(), s.output.exports.end(), format) ==
          s.output.exports.end())
        fs::remove(fs::path(out_dir) / (std::string("track.") + format), ec);
    summary.commit();
  }
  return run;
}

namespace {

/// visit_params() visitor that writes every key's value into a JSON object.
struct JsonWriter {
  ordered_json& j;
  void number(const char* k, double& x, Range, const char*, const char*) { j[k] = x; }
  void flag(const char* k, bool& x, const char*) { j[k] = x; }
  void choice(const char* k, std::string& x, std::initializer_list<const char*>, const char*) {
    j[k] = x;
  }
};

/// The values AFTC ran with: its `auto` gains and switches resolved (docs/equations.md).
ordered_json resolved_aftc_json(const Scenario& s) {
  ordered_json j;
  JsonWriter w{j};
  AftcParams p = resolved_params(resolve_aftc_params(s.controller.aftc, controller_context(s)));
  visit_params(w, p);
  return j;
}

/// Finds one numeric key among the visited parameters.
struct NumberFinder {
  const std::string& name;
  double value = std::numeric_limits<double>::quiet_NaN();
  void number(const char* k, double& x, Range, const char*, const char*) {
    if (name == k) value = x;
  }
  void flag(const char*, bool&, const char*) {}
  void choice(const char*, std::string&, std::initializer_list<const char*>, const char*) {}
};

}  // namespace

double resolved_aftc_number(const Scenario& s, const std::string& name) {
  NumberFinder f{name};
  AftcParams p = resolved_params(resolve_aftc_params(s.controller.aftc, controller_context(s)));
  visit_params(f, p);
  return f.value;
}

std::string summary_json(const Scenario& s, const RunArtifacts& run) {
  ordered_json j;
  const RunResult& r = run.result;
  j["status"] = run_status_name(r.status);
  j["scenario"] = s.name;
  j["scenario_file"] = s.file;
  j["controller"] = run.controller;
  j["duration"] = s.loop.duration;
  j["control_period"] = s.loop.control_period;
  j["t_end"] = r.t_end;
  if (r.status == RunStatus::diverged) {
    j["diverged"] = {{"reason", r.reason},
                     {"t", r.t_end},
                     {"state",
                      {{"x", r.final_state.x},
                       {"y", r.final_state.y},
                       {"psi", r.final_state.psi},
                       {"u", r.final_state.u},
                       {"v", r.final_state.v},
                       {"r", r.final_state.r}}}};
  }
  j["u_d"] = s.controller.u_d;
  const ActuatorLimits& l = s.truth.limits;
  j["limits"] = {{"tau_u_min", l.tau_u_min},
                 {"tau_u_max", l.tau_u_max},
                 {"tau_r_min", l.tau_r_min},
                 {"tau_r_max", l.tau_r_max}};
  j["vessel_preset"] = s.vessel_preset;
  {  // the nominal model the controller was given (controller_context(), docs/vessels.md)
    const ControllerContext ctx = controller_context(s);
    const VesselParams n = ctx.nominal;
    j["nominal_model"] = {{"m11", n.m11}, {"m22", n.m22}, {"m33", n.m33},
                          {"d11", n.d11}, {"d22", n.d22}, {"d33", n.d33}};
    if (!ctx.nominal_terms.diagonal()) {  // the coupled terms the robust rules read
      ordered_json terms;
      JsonWriter w{terms};
      ManeuveringTerms t = ctx.nominal_terms;
      visit_params(w, t);
      j["nominal_model"]["terms"] = terms;
    }
  }
  j["disturbance_preset"] = s.disturbance_preset;
  if (!s.weather_preset.empty() || s.truth.wind.active() || s.truth.waves.active()) {
    // The weather of the run (docs/model.md, "Wind", "Waves", "Weather"); absent without any.
    ordered_json env;
    env["weather_preset"] = s.weather_preset;
    const WindSpec& w = s.truth.wind;
    if (w.active())
      env["wind"] = {{"speed", w.speed},
                     {"direction_deg", w.direction * 180.0 / kPi},
                     {"gusts_std", w.gusts.std},
                     {"gusts_time_constant", w.gusts.time_constant}};
    const WaveSpec& v = s.truth.waves;
    if (v.active())
      env["waves"] = {{"hs", v.hs},
                      {"tp", v.tp},
                      {"direction_deg", v.direction * 180.0 / kPi},
                      {"spectrum", v.spectrum},
                      {"spreading", v.spreading}};
    j["environment"] = env;
  }
  j["fault_periods"] = r.fault_periods;
  j["faults"] = {
      {"periods", r.fault_periods},
      {"of_periods", r.periods},
      {"first_t", r.fault_periods ? ordered_json(r.first_fault_t) : ordered_json(nullptr)},
      {"in_last_fifth", r.fault_periods_tail}};
  if (run.controller == "aftc") j["aftc_resolved"] = resolved_aftc_json(s);
  j["metrics"] = metrics_json(r.metrics);
  if (r.monitor) {
    const MonitorSummary& m = *r.monitor;
    // Bounded in the sense of the UUB claim (eq. 93): finite, and the second half of the run never
    // exceeds the first half's peak.
    j["lyapunov"] = {{"initial", m.initial},
                     {"max", m.max},
                     {"max_last_half", m.max_last_half},
                     {"final", m.final},
                     {"finite", m.finite},
                     {"bounded", m.finite && m.max_last_half <= m.max}};
  }
  if (r.sensors) {
    const SensorStats& st = *r.sensors;
    ordered_json sj;
    sj["seed"] = st.seed;
    for (const auto& [name, c] :
         {std::pair{"gnss", &st.gnss}, std::pair{"heading", &st.heading},
          std::pair{"velocity", &st.velocity}, std::pair{"yaw_rate", &st.yaw_rate}})
      sj[name] = {{"taken", c->taken},
                  {"delivered", c->delivered},
                  {"dropped", c->dropped},
                  {"outage", c->outage}};
    j["sensors"] = sj;
  }
  if (r.navigation) {
    const NavigationSettings& ns = s.loop.navigation;
    ordered_json nj;
    nj["model"] = ns.model == NavigationModel::nominal ? "nominal" : "kinematic";
    nj["horizon"] = static_cast<double>(ns.horizon_periods) * ns.control_period;
    nj["fault_periods"] = r.navigation->fault_periods;
    nj["nees_mean"] = r.navigation_nees_mean;
    for (int c = 0; c < kNavigationChannels; ++c) {
      const NavigationChannelStats& st = r.navigation->channels[static_cast<std::size_t>(c)];
      const long judged = st.fused + st.rejected;
      nj["channels"][navigation_channel_name(static_cast<NavigationChannel>(c))] = {
          {"received", st.received},
          {"fused", st.fused},
          {"rejected", st.rejected},
          {"invalid", st.invalid},
          {"late", st.late},
          {"restarts", st.restarts},
          {"nis_mean", judged ? ordered_json(st.nis_sum / static_cast<double>(judged))
                              : ordered_json(nullptr)}};
    }
    j["navigation"] = nj;
  }
  if (const auto* poly = std::get_if<PolylinePath>(&s.path); poly && !r.waypoints.empty()) {
    // Waypoint paths: when each waypoint's acceptance circle was reached (docs/outputs.md).
    ordered_json wps = ordered_json::array(), missed = ordered_json::array();
    for (std::size_t k = 0; k < r.waypoints.size(); ++k) {
      const auto& p = poly->waypoints()[k];
      ordered_json w;
      w["index"] = k;
      if (s.mission) w["source"] = s.mission->source[k];
      w["x"] = p.x;
      w["y"] = p.y;
      if (s.loop.geodetic) {
        const GeoPoint g = s.loop.geodetic->to_geo({p.x, p.y});
        w["lat"] = g.lat_deg;
        w["lon"] = g.lon_deg;
      }
      w["acceptance_radius"] = s.route.acceptance_radius[k];
      if (s.mission && k < s.mission->pass.size() && s.mission->pass[k] > 1)
        w["pass"] = s.mission->pass[k];
      w["reached"] = r.waypoints[k].reached;
      w["t"] = r.waypoints[k].reached ? ordered_json(r.waypoints[k].t) : ordered_json(nullptr);
      w["closest_approach"] = std::isfinite(r.waypoints[k].closest)
                                  ? ordered_json(r.waypoints[k].closest)
                                  : ordered_json(nullptr);
      if (!r.waypoints[k].reached) missed.push_back(k);
      wps.push_back(w);
    }
    // The mission report (docs/outputs.md): how the run ended against the route.
    ordered_json m;
    if (s.mission) m["file"] = s.mission->file;
    if (s.mission && s.mission->frame)
      m["origin"] = {{"lat", s.mission->frame->origin().lat_deg},
                     {"lon", s.mission->frame->origin().lon_deg}};
    m["end"] = s.route.stop_at_end ? "stop" : "continue";
    m["duration"] = s.duration_auto ? ordered_json("auto") : ordered_json(s.loop.duration);
    if (s.duration_auto) m["duration_cap"] = s.loop.duration;
    m["completed"] = r.mission_complete;
    m["mission_time"] = r.mission_complete ? ordered_json(r.mission_time) : ordered_json(nullptr);
    m["waypoints"] = r.waypoints.size();
    m["reached"] = r.waypoints.size() - missed.size();
    m["missed"] = missed.size();
    m["distance_sailed"] = r.metrics.distance_sailed;
    m["energy"] = r.metrics.energy;
    if (s.mission) {
      m["jumps"] = s.mission->jumps;
      m["payload_commands"] = s.mission->payload;
    }
    j["mission"] = m;
    j["waypoints"] = wps;
    j["missed"] = missed;
  }
  if (s.output.origin)
    j["origin"] = {{"lat", s.output.origin->lat_deg}, {"lon", s.output.origin->lon_deg}};
  j["recorded_rows"] = run.recorder ? run.recorder->total_rows() : 0;
  j["warnings"] = run.warnings;
  j["warning_kinds"] = run.warning_kinds;
  // Names and paths come from the user and need not be UTF-8 (a Latin-1 scenario name, a file
  // name with any bytes): replace invalid bytes by U+FFFD instead of throwing after the run.
  return j.dump(2, ' ', false, ordered_json::error_handler_t::replace);
}

CompareResult compare_controllers(const Scenario& s, const std::vector<std::string>& types,
                                  const std::string& out_dir, const std::atomic<bool>* stop) {
  CompareResult out;
  for (const auto& t : types) check_run(s, t, s.output.stream && !out_dir.empty());
  for (const auto& t : types) {
    std::string dir;
    if (!out_dir.empty()) {
      dir = (fs::path(out_dir) / t).string();
      prepare_output_dir(dir, {}, true);
    }
    out.runs.push_back(run_scenario(s, t, dir, stop));
  }
  std::ostringstream md;
  md << "# " << s.name << ": controller comparison\n\n| metric |";
  for (const auto& r : out.runs) md << " " << r.controller << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < out.runs.size(); ++i) md << "---:|";
  md << "\n| status |";
  for (const auto& r : out.runs) md << " " << run_status_name(r.result.status) << " |";
  md << "\n";
  const auto names = metric_list(Metrics{});
  for (std::size_t k = 0; k < names.size(); ++k) {
    md << "| " << names[k].first << " |";
    for (const auto& r : out.runs) {
      const double v = metric_list(r.result.metrics)[k].second;
      md << " ";
      if (std::isnan(v))
        md << "never";
      else
        md << std::setprecision(4) << v;
      md << " |";
    }
    md << "\n";
  }
  out.markdown = md.str();
  ordered_json j;
  j["scenario"] = s.name;
  j["controllers"] = types;
  for (const auto& r : out.runs) {
    j["results"][r.controller] = {{"status", run_status_name(r.result.status)},
                                  {"metrics", metrics_json(r.result.metrics)}};
  }
  out.json = j.dump(2, ' ', false, ordered_json::error_handler_t::replace);
  if (!out_dir.empty()) {
    write_file_atomic((fs::path(out_dir) / "compare.json").string(), out.json + "\n");
    write_file_atomic((fs::path(out_dir) / "compare.md").string(), out.markdown);
  }
  return out;
}

}  // namespace coxswain
