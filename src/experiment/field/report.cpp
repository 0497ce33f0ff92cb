// runs.csv, field.md and field.json of a battery (report.hpp, docs/field.md "Outputs").
#include "report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "../campaign/csv.hpp"
#include "../campaign/random.hpp"
#include "../campaign/stats.hpp"
#include "cases.hpp"

namespace coxswain {
namespace {

using detail::format_double;
using nlohmann::ordered_json;

/// The metrics whose median and 90th percentile the reports give.
const char* const kSummaryMetrics[] = {"iea_ye",   "settling_time_ye", "tv_tau_u",
                                       "tv_tau_r", "activity_tau_u",   "activity_tau_r"};

/// The breakdowns of the success rate: the axes, and the path type beside the path.
struct Breakdown {
  std::string name;  // "vessel", "path_type", ...
  std::vector<std::string> values;
  std::function<std::size_t(const FieldCase&)> value_of;
};

/// A per-vessel axis (sensors, weather) by the value each vessel has: the sensors by the set
/// each vessel is measured with (the model basins' apart), the weather by its preset.
Breakdown per_vessel(const FieldSpec& spec, FieldAxis axis) {
  Breakdown b;
  b.name = field_axis_name(axis);
  std::vector<std::vector<std::size_t>> value_of(spec.vessels.size());
  for (std::size_t v = 0; v < spec.vessels.size(); ++v)
    for (const auto& name :
         axis == FieldAxis::sensors ? spec.vessels[v].sensors : spec.vessels[v].weather) {
      auto it = std::find(b.values.begin(), b.values.end(), name);
      if (it == b.values.end()) it = b.values.insert(b.values.end(), name);
      value_of[v].push_back(static_cast<std::size_t>(it - b.values.begin()));
    }
  b.value_of = [value_of, axis](const FieldCase& c) {
    return value_of[c.at[static_cast<std::size_t>(FieldAxis::vessel)]]
                   [c.at[static_cast<std::size_t>(axis)]];
  };
  return b;
}

std::vector<Breakdown> breakdowns(const FieldSpec& spec) {
  std::vector<Breakdown> out;
  auto axis = [&](FieldAxis a) {
    Breakdown b;
    b.name = field_axis_name(a);
    for (std::size_t i = 0; i < spec.axis_size(a); ++i) b.values.push_back(spec.axis_value(a, i));
    b.value_of = [a](const FieldCase& c) { return c.at[static_cast<std::size_t>(a)]; };
    return b;
  };
  Breakdown types;
  types.name = "path_type";
  std::vector<std::size_t> type_of_path;
  for (const auto& p : spec.paths) {
    auto it = std::find(types.values.begin(), types.values.end(), p.type);
    if (it == types.values.end()) it = types.values.insert(types.values.end(), p.type);
    type_of_path.push_back(static_cast<std::size_t>(it - types.values.begin()));
  }
  types.value_of = [type_of_path](const FieldCase& c) {
    return type_of_path[c.at[static_cast<std::size_t>(FieldAxis::path)]];
  };
  out.push_back(axis(FieldAxis::vessel));
  out.push_back(per_vessel(spec, FieldAxis::sensors));
  out.push_back(axis(FieldAxis::current));
  out.push_back(per_vessel(spec, FieldAxis::weather));
  out.push_back(std::move(types));
  for (FieldAxis a : {FieldAxis::path, FieldAxis::offset, FieldAxis::disturbance,
                      FieldAxis::heading, FieldAxis::motion, FieldAxis::speed})
    out.push_back(axis(a));
  return out;
}

struct Count {
  std::uint64_t runs = 0, succeeded = 0;
  double rate() const { return runs ? static_cast<double>(succeeded) / runs : 0.0; }
};

/// The quantile of values where "never" is +inf: null when it falls on or next to a never.
ordered_json quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return nullptr;
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const bool exact = h == static_cast<double>(lo) || lo + 1 >= sorted.size();
  if (std::isinf(sorted[lo]) || (!exact && std::isinf(sorted[lo + 1]))) return nullptr;
  return exact ? sorted[lo] : detail::percentile(sorted, p);
}

/// One controller's results.
struct Group {
  Count total;
  std::uint64_t ok = 0, faulted = 0, diverged = 0, invalid = 0;
  std::vector<std::vector<Count>> by;  // per breakdown, per value
  std::vector<std::pair<std::string, std::uint64_t>> failed_criteria;
  std::vector<std::vector<double>> metrics;  // per kSummaryMetrics, over ok runs, sorted
  std::vector<const FieldRun*> failed;
};

Group group_of(const FieldResult& r, std::size_t k, const std::vector<Breakdown>& bds) {
  Group g;
  for (const auto& b : bds) g.by.emplace_back(b.values.size());
  for (const auto& c : field_criteria_names()) g.failed_criteria.emplace_back(c, 0);
  g.metrics.resize(std::size(kSummaryMetrics));
  const std::size_t nk = r.controllers.size();
  for (std::size_t i = 0; i < r.cases.size(); ++i) {
    const FieldRun& run = r.runs[i * nk + k];
    if (!r.cases[i].feasible()) continue;
    const bool ok = run.success();
    ++g.total.runs;
    g.total.succeeded += ok;
    g.ok += run.row.status == EvaluationStatus::ok;
    g.faulted += run.row.status == EvaluationStatus::faulted;
    g.diverged += run.row.status == EvaluationStatus::diverged;
    g.invalid += run.row.status == EvaluationStatus::invalid;
    for (std::size_t b = 0; b < bds.size(); ++b) {
      Count& c = g.by[b][bds[b].value_of(r.cases[i])];
      ++c.runs;
      c.succeeded += ok;
    }
    for (const auto& f : run.failures)
      for (auto& [name, n] : g.failed_criteria) n += name == f;
    if (!ok) g.failed.push_back(&run);
    if (run.row.status != EvaluationStatus::ok) continue;
    for (std::size_t m = 0; m < std::size(kSummaryMetrics); ++m) {
      const double v = run.row.metric(kSummaryMetrics[m]);
      g.metrics[m].push_back(std::isnan(v) ? std::numeric_limits<double>::infinity() : v);
    }
  }
  for (auto& v : g.metrics) std::sort(v.begin(), v.end());
  return g;
}

std::string text(const ordered_json& v) {
  if (v.is_null()) return "never";
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v.get<double>());
  return b;
}

std::string rate_text(const Count& c) {
  if (c.runs == 0) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%llu/%llu (%.1f %%)", static_cast<unsigned long long>(c.succeeded),
                static_cast<unsigned long long>(c.runs), 100.0 * c.rate());
  return b;
}

/// A word for a shell: bare when it holds only safe characters, else in single quotes.
std::string shell_word(const std::string& s) {
  const bool safe = !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char ch) {
    return std::isalnum(ch) || std::string_view("_./=,:+-@%").find(ch) != std::string_view::npos;
  });
  if (safe) return s;
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

ordered_json case_values(const FieldSpec& spec, const FieldCase& c) {
  ordered_json j;
  for (std::size_t a = 0; a < kFieldAxes; ++a)
    j[field_axis_name(static_cast<FieldAxis>(a))] =
        spec.case_value(static_cast<FieldAxis>(a), c.at);
  j["path_type"] = spec.paths[c.at[static_cast<std::size_t>(FieldAxis::path)]].type;
  j["u_d"] = c.speed;
  j["duration"] = c.duration;
  return j;
}

std::string case_text(const FieldSpec& spec, const FieldCase& c) {
  auto v = [&](FieldAxis a) { return spec.case_value(a, c.at); };
  return v(FieldAxis::vessel) + ", " + v(FieldAxis::path) + ", " + v(FieldAxis::offset) + " m, " +
         v(FieldAxis::heading) + " deg, " + v(FieldAxis::disturbance) + ", " +
         v(FieldAxis::motion) + ", " + v(FieldAxis::speed) + "x, " + v(FieldAxis::sensors) +
         ", current " + v(FieldAxis::current) + ", weather " + v(FieldAxis::weather);
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string csv_of(const FieldResult& r) {
  std::vector<std::string> head = {"case"};
  for (std::size_t a = 0; a < kFieldAxes; ++a)
    head.emplace_back(field_axis_name(static_cast<FieldAxis>(a)));
  for (const char* c : {"path_type", "u_d", "duration", "kappa_max", "controller", "label",
                        "status", "success", "failures", "fault_periods"})
    head.emplace_back(c);
  for (const auto& m : metric_names()) head.push_back(m);
  std::string out = detail::join_csv(head) + "\n";
  const std::size_t nk = r.controllers.size();
  std::vector<std::string> f;
  for (std::size_t i = 0; i < r.cases.size(); ++i) {
    const FieldCase& c = r.cases[i];
    for (std::size_t k = 0; k < nk; ++k) {
      const FieldRun& run = r.runs[i * nk + k];
      f.assign({std::to_string(c.index)});
      for (std::size_t a = 0; a < kFieldAxes; ++a)
        f.push_back(r.spec.case_value(static_cast<FieldAxis>(a), c.at));
      f.push_back(r.spec.paths[c.at[static_cast<std::size_t>(FieldAxis::path)]].type);
      f.push_back(format_double(c.speed));
      f.push_back(format_double(c.duration));
      f.push_back(format_double(c.kappa_max));
      f.push_back(r.controllers[k]);
      f.push_back(r.labels[k]);
      f.push_back(c.feasible() ? status_name(run.row.status) : "infeasible");
      f.push_back(run.success() ? "1" : "0");
      f.push_back(join(run.failures, ";"));
      f.push_back(std::to_string(run.row.fault_periods));
      for (std::size_t m = 0; m < metric_names().size(); ++m)
        f.push_back(m < run.row.metrics.size() && !std::isnan(run.row.metrics[m])
                        ? format_double(run.row.metrics[m])
                        : "");
      out += detail::join_csv(f) + "\n";
    }
  }
  return out;
}

}  // namespace

std::string field_rerun_command(const FieldSpec& spec, std::uint64_t case_index,
                                const std::string& controller) {
  std::string cmd = "coxswain field";
  if (spec.battery != kDefaultFieldBattery) cmd += " " + shell_word(spec.battery);
  cmd += " --case " + std::to_string(case_index) + " --controllers " + shell_word(controller);
  for (const auto& o : spec.overrides) cmd += " --set " + shell_word(o);
  return cmd;
}

namespace detail {

void field_report(FieldResult& r) {
  const FieldSpec& spec = r.spec;
  const std::vector<Breakdown> bds = breakdowns(spec);
  std::vector<Group> groups;
  for (std::size_t k = 0; k < r.controllers.size(); ++k) groups.push_back(group_of(r, k, bds));
  std::uint64_t feasible = 0;
  for (const auto& c : r.cases) feasible += c.feasible();
  const std::uint64_t grid = field_grid_size(spec);
  auto case_at = [&](const FieldRun& run) -> const FieldCase& {
    return *std::lower_bound(r.cases.begin(), r.cases.end(), run.case_index,
                             [](const FieldCase& c, std::uint64_t i) { return c.index < i; });
  };

  // ---------------------------------------------------------------- field.json
  ordered_json j = {{"format", "coxswain-field-1"}, {"battery", spec.battery},
                    {"battery_file", spec.source},  {"scenario", spec.name},
                    {"overrides", spec.overrides},  {"stride", r.stride},
                    {"grid_cases", grid},           {"cases", r.cases.size()},
                    {"feasible", feasible},         {"infeasible", r.cases.size() - feasible},
                    {"complete", r.complete}};
  j["criteria"] = {{"max_rms_ye_tail", r.criteria.max_rms_ye_tail},
                   {"max_rms_ye_tail_coarse", r.criteria.max_rms_ye_tail_coarse},
                   {"coarse_sensors", r.criteria.coarse_sensors},
                   {"max_chatter", r.criteria.max_chatter},
                   {"max_saturated_fraction_tail", r.criteria.max_saturated_fraction},
                   {"max_speed_error", r.criteria.max_speed_error},
                   {"max_activity", r.criteria.max_activity},
                   {"tail_fraction", kFieldTailFraction}};
  j["feasibility"] = {{"thrust_fraction", spec.feasibility.thrust_fraction}};
  // Each axis's values as runs.csv and `by` name them (the sensors and the weather: every value
  // of every vessel).
  ordered_json axes;
  for (std::size_t a = 0; a < kFieldAxes; ++a) {
    ordered_json values = ordered_json::array();
    const auto axis = static_cast<FieldAxis>(a);
    if (axis == FieldAxis::sensors || axis == FieldAxis::weather) {
      for (const auto& b : bds)
        if (b.name == field_axis_name(axis))
          for (const auto& v : b.values) values.push_back(v);
    } else {
      for (std::size_t i = 0; i < spec.axis_size(static_cast<FieldAxis>(a)); ++i)
        values.push_back(spec.axis_value(static_cast<FieldAxis>(a), i));
    }
    axes[field_axis_name(static_cast<FieldAxis>(a))] = values;
  }
  j["axes"] = axes;
  ordered_json ctrls = ordered_json::array();
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const Group& g = groups[k];
    ordered_json c;
    c["controller"] = r.controllers[k];
    c["label"] = r.labels[k];
    c["runs"] = g.total.runs;
    c["succeeded"] = g.total.succeeded;
    c["success_rate"] = g.total.rate();
    c["status"] = {
        {"ok", g.ok}, {"faulted", g.faulted}, {"diverged", g.diverged}, {"invalid", g.invalid}};
    ordered_json fc;
    for (const auto& [name, n] : g.failed_criteria) fc[name] = n;
    c["failed_criteria"] = fc;
    ordered_json by;
    for (std::size_t b = 0; b < bds.size(); ++b) {
      ordered_json vals;
      for (std::size_t v = 0; v < bds[b].values.size(); ++v)
        vals[bds[b].values[v]] = {{"runs", g.by[b][v].runs},
                                  {"succeeded", g.by[b][v].succeeded},
                                  {"success_rate", g.by[b][v].rate()}};
      by[bds[b].name] = vals;
    }
    c["by"] = by;
    ordered_json ms;
    for (std::size_t m = 0; m < std::size(kSummaryMetrics); ++m)
      ms[kSummaryMetrics[m]] = {{"n", g.metrics[m].size()},
                                {"median", quantile(g.metrics[m], 0.5)},
                                {"p90", quantile(g.metrics[m], 0.9)}};
    c["metrics"] = ms;
    ordered_json failed = ordered_json::array();
    for (const FieldRun* run : g.failed) {
      const FieldCase& fcase = case_at(*run);
      failed.push_back({{"case", run->case_index},
                        {"values", case_values(spec, fcase)},
                        {"status", status_name(run->row.status)},
                        {"failures", run->failures},
                        {"message", run->row.message},
                        {"rerun", field_rerun_command(spec, run->case_index, r.controllers[k])}});
    }
    c["failed"] = failed;
    ctrls.push_back(c);
  }
  j["controllers"] = ctrls;
  ordered_json inf = ordered_json::array();
  for (const auto& c : r.cases)
    if (!c.feasible())
      inf.push_back(
          {{"case", c.index}, {"values", case_values(spec, c)}, {"reasons", c.infeasible}});
  j["infeasible_cases"] = inf;
  r.json = j.dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";

  // ---------------------------------------------------------------- field.md
  std::ostringstream md;
  md << "# Field battery: " << spec.name << "\n\n"
     << r.cases.size() << " cases of a grid of " << grid;
  if (r.stride > 1) md << " (--stride " << r.stride << ")";
  md << " from " << spec.source << "; " << feasible << " feasible and run under "
     << join(r.labels, ", ") << ", " << (r.cases.size() - feasible)
     << " infeasible (listed at the end, not run).";
  if (!spec.overrides.empty()) md << " Overrides: `" << join(spec.overrides, "`, `") << "`.";
  md << "\n\nA run succeeds when it ends ok without a controller or filter fault and, over the "
        "last 20 % of the run, with the true RMS(y_e) < "
     << format_double(r.criteria.max_rms_ye_tail) << " m (< "
     << format_double(r.criteria.max_rms_ye_tail_coarse) << " m with "
     << join(r.criteria.coarse_sensors, ", ") << "), each input saturated in less than "
     << format_double(100 * r.criteria.max_saturated_fraction)
     << " % of the periods, the mean surge speed within "
     << format_double(100 * r.criteria.max_speed_error)
     << " % of the path's, activity_tau_u, activity_tau_r < "
     << format_double(r.criteria.max_activity) << " 1/s, and chatter_tau_u, chatter_tau_r < "
     << format_double(100 * r.criteria.max_chatter) << " % (docs/field.md).\n\n";
  md << "| controller | succeeded | IEA(y_e) median | p90 | settling time median | p90 | "
        "TV(tau_u) median | p90 | TV(tau_r) median | p90 | activity(tau_u) median | p90 | "
        "activity(tau_r) median | p90 |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < groups.size(); ++k) {
    md << "| " << r.labels[k] << " | " << rate_text(groups[k].total);
    for (std::size_t m = 0; m < std::size(kSummaryMetrics); ++m)
      md << " | " << text(quantile(groups[k].metrics[m], 0.5)) << " | "
         << text(quantile(groups[k].metrics[m], 0.9));
    md << " |\n";
  }
  md << "\nIEA in m s, settling time (|y_e| below output.settling_band until the end) in s, TV in "
        "N and N m, activity in 1/s; over the runs that ended ok.\n";
  for (std::size_t b = 0; b < bds.size(); ++b) {
    md << "\n## Success by " << bds[b].name << "\n\n| " << bds[b].name << " |";
    for (const auto& l : r.labels) md << " " << l << " |";
    md << "\n|---|";
    for (std::size_t k = 0; k < groups.size(); ++k) md << "---|";
    md << "\n";
    for (std::size_t v = 0; v < bds[b].values.size(); ++v) {
      md << "| " << bds[b].values[v] << " |";
      for (const auto& g : groups) md << " " << rate_text(g.by[b][v]) << " |";
      md << "\n";
    }
  }
  md << "\n## Criteria failed\n\n| criterion |";
  for (const auto& l : r.labels) md << " " << l << " |";
  md << "\n|---|";
  for (std::size_t k = 0; k < groups.size(); ++k) md << "---|";
  md << "\n";
  for (std::size_t c = 0; c < groups.front().failed_criteria.size(); ++c) {
    md << "| " << groups.front().failed_criteria[c].first << " |";
    for (const auto& g : groups) md << " " << g.failed_criteria[c].second << " |";
    md << "\n";
  }
  for (std::size_t k = 0; k < groups.size(); ++k) {
    md << "\n## Failed cases: " << r.labels[k] << " (" << groups[k].failed.size() << ")\n\n";
    if (groups[k].failed.empty()) continue;
    md << "| case | vessel, path, offset, heading, disturbance, motion, speed, sensors, current, "
          "weather "
          "| failed | rerun |\n"
          "|---|---|---|---|\n";
    for (const FieldRun* run : groups[k].failed)
      md << "| " << run->case_index << " | " << case_text(spec, case_at(*run)) << " | "
         << join(run->failures, ", ") << " | `"
         << field_rerun_command(spec, run->case_index, r.controllers[k]) << "` |\n";
  }
  md << "\n## Infeasible cases (" << (r.cases.size() - feasible) << ")\n\n";
  if (feasible < r.cases.size()) {
    md << "| case | vessel, path, offset, heading, disturbance, motion, speed, sensors, current, "
          "weather "
          "| why |\n"
          "|---|---|---|\n";
    for (const auto& c : r.cases)
      if (!c.feasible())
        md << "| " << c.index << " | " << case_text(spec, c) << " | " << join(c.infeasible, "; ")
           << " |\n";
  }
  r.markdown = md.str();
  r.csv = csv_of(r);
}

}  // namespace detail
}  // namespace coxswain
