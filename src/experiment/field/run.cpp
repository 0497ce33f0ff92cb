// Running a battery: plan every case, evaluate the feasible ones under each controller, judge
// them, write the reports (field.hpp, docs/field.md).
#include "coxswain/experiment/run.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <thread>

#include "cases.hpp"
#include "coxswain/experiment/field.hpp"
#include "coxswain/experiment/output.hpp"
#include "report.hpp"

namespace coxswain {
namespace {

/// A case's loader problems, each said to be about that case.
[[noreturn]] void rethrow_for_case(const ScenarioError& e, std::uint64_t index) {
  std::vector<InputIssue> issues = e.issues();
  for (auto& i : issues) i.message = "case " + std::to_string(index) + ": " + i.message;
  throw ScenarioError(std::move(issues));
}

/// "aftc", or "aftc robust" when the scenario gives the controller a profile key (e.g. --set
/// controller.aftc.profile=robust).
std::string controller_label(const Scenario& s, const std::string& type) {
  std::string section = type;
  std::replace(section.begin(), section.end(), '-', '_');
  const std::string key = "controller." + section + ".profile";
  for (const auto& k : s.keys)
    if (k.key == key && !k.text.empty()) return type + " " + k.text;
  return type;
}

/// Rank 0 prepares the output directory; every rank learns whether it could (an error on rank 0
/// alone must not leave the others waiting in the evaluation).
void prepare_outputs(const FieldOptions& opt, CampaignTransport* t) {
  std::string error;
  if (!t || t->rank() == 0) {
    try {
      prepare_output_dir(opt.out_dir, {"runs.csv", "field.md", "field.json"}, opt.force);
    } catch (const OutputError& e) {
      error = e.what();
      if (error.empty()) error = "cannot prepare " + opt.out_dir;
    }
  }
  if (t) t->broadcast(error);
  if (!error.empty()) throw OutputError(error);
}

/// Every selected case, built on `threads` threads (each loads its scenario twice: about a
/// millisecond). The first invalid case (in index order) is reported; RunStopped once `stop` is
/// set (checked before each case).
std::vector<FieldCase> plan_cases(const FieldSpec& spec, const std::vector<std::uint64_t>& sel,
                                  int threads, const std::atomic<bool>* stop) {
  const detail::FieldCaseBuilder builder(spec, sel, stop);
  std::vector<FieldCase> cases(sel.size());
  std::vector<std::exception_ptr> errors(sel.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < sel.size();) {
      if (stop && stop->load()) break;
      try {
        cases[k] = builder.build(sel[k]);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  const unsigned n = threads > 0 ? static_cast<unsigned>(threads)
                                 : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::min<std::size_t>(n, sel.size()); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (stop && stop->load()) throw RunStopped();
  for (std::size_t k = 0; k < sel.size(); ++k) {
    if (!errors[k]) continue;
    try {
      std::rethrow_exception(errors[k]);
    } catch (const ScenarioError& e) {
      rethrow_for_case(e, sel[k]);
    }
  }
  return cases;
}

}  // namespace

std::vector<std::string> field_controllers(const std::vector<std::string>& names) {
  if (names.empty())
    throw ScenarioError({{"--controllers", 0, 0, "", "expected at least one controller"}});
  std::vector<std::string> out;
  for (const auto& n : names) {
    const auto& all = controller_types();
    if (std::find(all.begin(), all.end(), n) == all.end()) {
      std::string msg = "unknown controller '" + n + "' (aftc, annc, los-pid)";
      const std::string near = closest_match(n, all);
      if (!near.empty()) msg += "; did you mean '" + near + "'?";
      throw ScenarioError({{"--controllers", 0, 0, "", msg}});
    }
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  }
  return out;
}

double FieldCriteria::rms_bound(const std::string& sensors) const {
  const bool coarse =
      std::find(coarse_sensors.begin(), coarse_sensors.end(), sensors) != coarse_sensors.end();
  return coarse ? max_rms_ye_tail_coarse : max_rms_ye_tail;
}

const std::vector<std::string>& field_criteria_names() {
  static const std::vector<std::string> names = {"status",
                                                 "faults",
                                                 "rms_ye_tail",
                                                 "chatter_tau_u",
                                                 "chatter_tau_r",
                                                 "saturated_fraction_tail_tau_u",
                                                 "saturated_fraction_tail_tau_r",
                                                 "progress",
                                                 "activity_tau_u",
                                                 "activity_tau_r"};
  return names;
}

std::vector<std::string> field_failures(const EvaluationRow& row, const FieldCriteria& c,
                                        const std::string& sensors) {
  if (row.status != EvaluationStatus::ok) return {"status"};
  std::vector<std::string> out;
  if (row.fault_periods > 0) out.emplace_back("faults");
  auto below = [&](const char* metric, double bound) {
    if (!(row.metric(metric) < bound)) out.emplace_back(metric);
  };
  below("rms_ye_tail", c.rms_bound(sensors));
  below("chatter_tau_u", c.max_chatter);
  below("chatter_tau_r", c.max_chatter);
  below("saturated_fraction_tail_tau_u", c.max_saturated_fraction);
  below("saturated_fraction_tail_tau_r", c.max_saturated_fraction);
  // Progress: the tail's mean surge speed within max_speed_error of the path's (NaN fails).
  const double u = row.metric("mean_u_tail"), u_d = row.metric("mean_u_d_tail");
  if (!(std::abs(u - u_d) < c.max_speed_error * u_d)) out.emplace_back("progress");
  below("activity_tau_u", c.max_activity);
  below("activity_tau_r", c.max_activity);
  return out;
}

FieldResult run_field(const FieldOptions& opt) {
  FieldResult r;
  r.controllers = field_controllers(opt.controllers);
  r.spec = read_field_spec(opt.battery, opt.overrides, opt.cancel);
  r.stride = opt.stride;
  r.criteria = opt.criteria;
  const std::vector<std::uint64_t> selection = field_selection(r.spec, opt.stride);
  r.cases = plan_cases(r.spec, selection, opt.threads, opt.cancel);
  {
    const Scenario first = field_case_scenario(r.spec, r.cases.front());
    for (const auto& type : r.controllers) r.labels.push_back(controller_label(first, type));
  }
  CampaignTransport* t = opt.transport && opt.transport->size() > 1 ? opt.transport : nullptr;
  if (!opt.out_dir.empty()) prepare_outputs(opt, t);

  std::vector<ScenarioVariant> variants;
  std::vector<std::size_t> run_of_variant;
  r.runs.reserve(r.cases.size() * r.controllers.size());
  for (const FieldCase& c : r.cases)
    for (std::size_t k = 0; k < r.controllers.size(); ++k) {
      FieldRun run;
      run.case_index = c.index;
      run.controller = k;
      if (c.feasible()) {
        run_of_variant.push_back(r.runs.size());
        variants.push_back({r.spec.battery, "", c.overrides, r.controllers[k]});
      } else {
        run.failures = {"infeasible"};
      }
      r.runs.push_back(std::move(run));
    }
  EvaluationOptions eo;
  eo.threads = opt.threads;
  eo.cancel = opt.cancel;
  eo.progress = opt.progress;
  eo.transport = t;
  std::vector<EvaluationRow> rows = evaluate_variants(variants, eo);
  r.complete = true;
  for (std::size_t v = 0; v < rows.size(); ++v) {
    FieldRun& run = r.runs[run_of_variant[v]];
    run.row = std::move(rows[v]);
    if (run.row.status == EvaluationStatus::not_run) r.complete = false;
    const FieldCase& c = r.cases[run_of_variant[v] / r.controllers.size()];
    run.failures = field_failures(run.row, r.criteria, r.spec.case_value(FieldAxis::sensors, c.at));
  }
  detail::field_report(r);
  if (!r.complete || opt.out_dir.empty() || (t && t->rank() != 0)) return r;
  // field.json last: when present, it describes the other two.
  write_file_atomic(opt.out_dir + "/runs.csv", r.csv);
  write_file_atomic(opt.out_dir + "/field.md", r.markdown);
  write_file_atomic(opt.out_dir + "/field.json", r.json);
  return r;
}

}  // namespace coxswain
