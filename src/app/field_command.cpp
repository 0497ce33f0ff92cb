// `coxswain field` (field_command.hpp): argument checks, the progress bar, the summary printed.
#include "field_command.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "cli_support.hpp"
#include "coxswain/core/math.hpp"
#include "coxswain/core/text.hpp"
#include "coxswain/experiment/field.hpp"
#include "coxswain/experiment/output.hpp"
#include "coxswain/experiment/run.hpp"

namespace coxswain::cli {
namespace {

std::string fmt(double x) {
  return std::isnan(x) ? "never" : short_number(x);
}

std::uint64_t case_index(const FieldArgs& a) {
  return static_cast<std::uint64_t>(integer_option(
      a.case_index, "--case", 0, std::numeric_limits<long long>::max(), "a case index"));
}

}  // namespace

std::string field_out_dir(const FieldArgs& a) {
  if (!a.out_dir.empty()) return a.out_dir;
  return a.case_given ? "out/field-case-" + std::to_string(case_index(a)) : "out/field";
}

namespace {

/// --case N: the case's scenario under each controller, written as `coxswain compare` writes it
/// (DIR/<controller>/timeseries.csv and summary.json), and the verdict of each run.
int run_one_case(const FieldArgs& a, const std::vector<std::string>& types) {
  const std::uint64_t index = case_index(a);
  install_stop_handlers();
  const FieldSpec spec = read_field_spec(a.battery, a.sets, &g_stop);
  const FieldCase c = field_case(spec, index);
  const Scenario s = field_case_scenario(spec, c);
  const std::string out = field_out_dir(a);
  for (const auto& t : types) check_run(s, t, s.output.stream);
  for (const auto& t : types) {
    std::vector<std::string> warnings, kinds;
    add_pre_run_warnings(s, t, warnings, kinds);
    for (const auto& w : warnings) std::fprintf(stderr, "warning: %s: %s\n", t.c_str(), w.c_str());
  }
  prepare_output_dir(out, {"compare.json", "compare.md"}, a.force);
  std::printf("case       %llu of %s:", static_cast<unsigned long long>(c.index),
              spec.source.c_str());
  for (std::size_t ax = 0; ax < kFieldAxes; ++ax)
    std::printf(" %s %s%s", field_axis_name(static_cast<FieldAxis>(ax)),
                spec.case_value(static_cast<FieldAxis>(ax), c.at).c_str(),
                ax + 1 < kFieldAxes ? "," : "\n");
  std::printf("scenario   u_d %s m/s, duration %s s, start x %s y %s psi %s deg\n",
              fmt(c.speed).c_str(), fmt(c.duration).c_str(), fmt(c.start.x).c_str(),
              fmt(c.start.y).c_str(), fmt(c.start.psi * 180.0 / kPi).c_str());
  if (!c.feasible())
    for (const auto& why : c.infeasible)
      std::printf("infeasible %s (the battery does not run this case)\n", why.c_str());
  const CompareResult cr = compare_controllers(s, types, out, &g_stop);
  std::printf("\n%s\n", cr.markdown.c_str());
  bool diverged = false, faulted = false;
  for (const auto& run : cr.runs) {
    EvaluationRow row;
    row.status = controlled(run.result.status)             ? EvaluationStatus::ok
                 : run.result.status == RunStatus::faulted ? EvaluationStatus::faulted
                                                           : EvaluationStatus::diverged;
    row.fault_periods = static_cast<std::uint64_t>(run.result.fault_periods);
    for (const auto& [name, v] : metric_list(run.result.metrics)) row.metrics.push_back(v);
    const auto failures = field_failures(row, {}, spec.case_value(FieldAxis::sensors, c.at));
    std::string list;
    for (const auto& f : failures) list += (list.empty() ? "" : ", ") + f;
    std::printf("%-10s %s\n", run.controller.c_str(),
                failures.empty() ? "succeeds" : ("fails: " + list).c_str());
    diverged = diverged || run.result.status == RunStatus::diverged;
    faulted = faulted || run.result.status == RunStatus::faulted;
  }
  std::printf("written    %s/compare.md, %s/<controller>/timeseries.csv and summary.json\n",
              out.c_str(), out.c_str());
  return diverged ? kDiverged : (faulted ? kFaulted : kOk);
}

}  // namespace

CLI::App* add_field_command(CLI::App& app, FieldArgs& a) {
  auto* f = app.add_subcommand(
      "field", "the field battery: ordinary missions on every vessel, judged (docs/field.md)");
  f->add_option("battery", a.battery,
                std::string("battery file or shipped name (default ") + kDefaultFieldBattery + ")");
  f->add_option("--controllers", a.controllers, "comma-separated list (default aftc,annc,los-pid)");
  f->add_option("--threads", a.threads, "worker threads (default: one per core)");
  add_out_option(*f, a.out_dir,
                 "output directory (default out/field; with --case, out/field-case-N)");
  f->add_option("--set", a.sets, "override a scalar for every case: dotted.key=value (repeatable)");
  f->add_option("--stride", a.stride, "thin the grid to about one case in K, every value kept");
  f->add_option("--case", a.case_index, "rerun case N alone and write its run outputs")
      ->each([&a](const std::string&) { a.case_given = true; });
  f->add_flag("--quiet", a.quiet, "no progress bar");
  f->add_flag("--force", a.force, "overwrite earlier results in --out");
  return f;
}

int run_field_command([[maybe_unused]] int argc, [[maybe_unused]] char** argv, const FieldArgs& a) {
  const bool primary = launcher_rank() == 0;  // under mpirun only rank 0 speaks
  std::unique_ptr<CampaignTransport> transport;
  ProgressBar bar(!a.quiet && primary && ::isatty(STDERR_FILENO));
  try {
    const std::vector<std::string> types = field_controllers(split_list(a.controllers));
    const long long stride = integer_option(a.stride, "--stride", 1,
                                            std::numeric_limits<long long>::max(), "1: every case");
    const int threads =
        static_cast<int>(integer_option(a.threads, "--threads", 0, kMaxThreads, "0: one per core"));
    FieldArgs args = a;
    if (args.battery.empty()) args.battery = kDefaultFieldBattery;
    if (args.case_given) return run_one_case(args, types);
#ifdef COXSWAIN_WITH_MPI
    transport = make_mpi_transport(argc, argv);
#endif
    const FieldOptions opt{
        .battery = args.battery,
        .controllers = types,
        .overrides = args.sets,
        .stride = static_cast<std::uint64_t>(stride),
        .threads = threads,
        .out_dir = args.out_dir.empty() ? "out/field" : args.out_dir,
        .force = args.force,
        .criteria = {},
        .cancel = &g_stop,
        .progress =
            [&bar](const EvaluationProgress& p) {
              bar.update({p.total, p.done, p.done, p.total, p.faulted, p.diverged, p.invalid});
            },
        .transport = transport.get()};
    install_stop_handlers();
    const FieldResult r = run_field(opt);
    bar.finish();
    if (!primary) return r.complete ? kOk : 1;
    if (!r.complete) {
      std::fprintf(stderr, "stopped before every run was done: nothing written\n");
      return g_signal ? 128 + g_signal : 1;
    }
    std::uint64_t feasible = 0;
    for (const auto& c : r.cases) feasible += c.feasible();
    std::printf("field      %s: %zu cases of %llu (stride %llu), %llu feasible, %llu infeasible\n",
                r.spec.name.c_str(), r.cases.size(),
                static_cast<unsigned long long>(field_grid_size(r.spec)),
                static_cast<unsigned long long>(r.stride),
                static_cast<unsigned long long>(feasible),
                static_cast<unsigned long long>(r.cases.size() - feasible));
    const std::size_t nk = r.controllers.size();
    for (std::size_t k = 0; k < nk; ++k) {
      std::uint64_t ok = 0, runs = 0;
      for (std::size_t i = 0; i < r.cases.size(); ++i) {
        if (!r.cases[i].feasible()) continue;
        ++runs;
        ok += r.runs[i * nk + k].success();
      }
      std::printf("%-10s succeeded %llu/%llu (%.1f %%)\n", r.labels[k].c_str(),
                  static_cast<unsigned long long>(ok), static_cast<unsigned long long>(runs),
                  runs ? 100.0 * static_cast<double>(ok) / static_cast<double>(runs) : 0.0);
    }
    std::printf("written    %s/field.md, %s/field.json, %s/runs.csv\n", opt.out_dir.c_str(),
                opt.out_dir.c_str(), opt.out_dir.c_str());
    return kOk;
  } catch (...) {
    bar.finish();
    return report(std::current_exception(), primary);
  }
}

}  // namespace coxswain::cli
