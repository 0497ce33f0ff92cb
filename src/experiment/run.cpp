#include "coxswain/experiment/run.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "coxswain/experiment/output.hpp"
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
          {"tv_tau_u", m.tv_tau_u},
          {"tv_tau_r", m.tv_tau_r}};
}

RunArtifacts run_scenario(const Scenario& s, const std::string& controller_type,
                          const std::string& out_dir) {
  RunArtifacts run;
  std::unique_ptr<Controller> controller = make_controller(s, controller_type);
  run.controller = controller->type();
  std::unique_ptr<RunMonitor> monitor = s.output.lyapunov ? make_monitor(*controller) : nullptr;
  const auto columns = record_columns(*controller, monitor.get());
  const bool stream = s.output.stream && !out_dir.empty();
  const std::string csv_path = (fs::path(out_dir) / "timeseries.csv").string();
  std::unique_ptr<AtomicFile> csv_file;
  std::unique_ptr<CsvSink> sink;
  if (stream) {
    csv_file = std::make_unique<AtomicFile>(csv_path);
    sink = std::make_unique<CsvSink>(*csv_file, columns);
  }
  run.recorder = std::make_unique<Recorder>(
      columns, stream ? s.output.stream_chunk_rows : record_capacity(s.loop), sink.get());
  run.result = simulate(s.loop, s.truth, s.initial, *controller, run.recorder.get(), monitor.get());
  if (!out_dir.empty()) {
    if (stream) {
      csv_file->commit();
    } else {
      write_csv(csv_path, *run.recorder);
    }
    write_file_atomic((fs::path(out_dir) / "summary.json").string(), summary_json(s, run) + "\n");
  }
  return run;
}

std::string summary_json(const Scenario& s, const RunArtifacts& run) {
  ordered_json j;
  const RunResult& r = run.result;
  j["status"] = r.status == RunStatus::ok ? "ok" : "diverged";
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
  j["disturbance_preset"] = s.disturbance_preset;
  j["fault_periods"] = r.fault_periods;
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
  j["recorded_rows"] = run.recorder ? run.recorder->total_rows() : 0;
  j["warnings"] = run.warnings;
  return j.dump(2);
}

CompareResult compare_controllers(const Scenario& s, const std::vector<std::string>& types,
                                  const std::string& out_dir) {
  CompareResult out;
  for (const auto& t : types) {
    std::string dir;
    if (!out_dir.empty()) {
      dir = (fs::path(out_dir) / t).string();
      prepare_output_dir(dir, {}, true);
    }
    out.runs.push_back(run_scenario(s, t, dir));
  }
  std::ostringstream md;
  md << "# " << s.name << ": controller comparison\n\n| metric |";
  for (const auto& r : out.runs) md << " " << r.controller << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < out.runs.size(); ++i) md << "---:|";
  md << "\n| status |";
  for (const auto& r : out.runs) md << " " << (r.result.status == RunStatus::ok ? "ok" : "diverged") << " |";
  md << "\n";
  const auto names = metric_list(Metrics{});
  for (std::size_t k = 0; k < names.size(); ++k) {
    md << "| " << names[k].first << " |";
    for (const auto& r : out.runs) {
      const double v = metric_list(r.result.metrics)[k].second;
      md << " ";
      if (std::isnan(v)) md << "never";
      else md << std::setprecision(4) << v;
      md << " |";
    }
    md << "\n";
  }
  out.markdown = md.str();
  ordered_json j;
  j["scenario"] = s.name;
  j["controllers"] = types;
  for (const auto& r : out.runs) {
    j["results"][r.controller] = {{"status", r.result.status == RunStatus::ok ? "ok" : "diverged"},
                                  {"metrics", metrics_json(r.result.metrics)}};
  }
  out.json = j.dump(2);
  if (!out_dir.empty()) {
    write_file_atomic((fs::path(out_dir) / "compare.json").string(), out.json + "\n");
    write_file_atomic((fs::path(out_dir) / "compare.md").string(), out.markdown);
  }
  return out;
}

}  // namespace coxswain
