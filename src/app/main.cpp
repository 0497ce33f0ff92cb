// coxswain: the command-line tool. Thin: parses arguments, calls the library, maps outcomes to
// exit codes (0 ok, 2 invalid input or usage, 3 simulation diverged, 4 output error, 5 the
// controller faulted).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include "cli_support.hpp"
#include "coxswain/experiment/campaign.hpp"
#include "coxswain/experiment/output.hpp"
#include "coxswain/experiment/replay.hpp"
#include "coxswain/experiment/reproduce.hpp"
#include "coxswain/experiment/run.hpp"
#include "coxswain/experiment/transport.hpp"
#include "coxswain/scenario/parameter_docs.hpp"
#include "coxswain/scenario/scenario.hpp"
#include "field_command.hpp"
#include "tune_command.hpp"

namespace fs = std::filesystem;
using namespace coxswain;
using namespace coxswain::cli;

namespace {

/// The exit code of a run's status (docs/reliability.md).
int exit_code(RunStatus status) {
  switch (status) {
    case RunStatus::ok:
    case RunStatus::mission_complete:
      return kOk;
    case RunStatus::faulted:
      return kFaulted;
    case RunStatus::diverged:
      return kDiverged;
    case RunStatus::mission_incomplete:
      return kMissionIncomplete;
  }
  return kDiverged;
}

/// Warnings found after the run (those before it were printed when it started).
void print_run_warnings(const RunArtifacts& run, const std::string& prefix = "") {
  for (std::size_t i = 0; i < run.warnings.size(); ++i)
    if (run.warning_kinds[i] != kWarningStepSize && run.warning_kinds[i] != kWarningPathFit &&
        run.warning_kinds[i] != kWarningDuration)
      std::fprintf(stderr, "warning: %s%s\n", prefix.c_str(), run.warnings[i].c_str());
}

/// The mission report of a waypoint path: waypoints reached and missed (each with its reach time
/// and closest approach when the list is short), mission time, distance, energy.
void print_mission(const Scenario& s, const RunResult& r) {
  const Metrics& m = r.metrics;
  std::printf("mission    %.0f of %zu waypoints reached, %.0f missed; ", m.waypoints_reached,
              r.waypoints.size(), m.waypoints_missed);
  if (r.mission_complete)
    std::printf("the last at t = %.3f s", r.mission_time);
  else
    std::printf("the last not reached");
  std::printf("; %.1f m sailed, %.4g kJ\n", m.distance_sailed, m.energy / 1000.0);
  std::string missed;
  for (std::size_t k = 0; k < r.waypoints.size(); ++k)
    if (!r.waypoints[k].reached) missed += (missed.empty() ? "" : ", ") + std::to_string(k);
  if (!missed.empty()) std::printf("  missed   %s\n", missed.c_str());
  if (r.waypoints.size() > 12) return;  // the whole list is in summary.json
  for (std::size_t k = 0; k < r.waypoints.size(); ++k) {
    const WaypointVisit& w = r.waypoints[k];
    const std::string src = s.mission ? "  " + s.mission->source[k] : "";
    if (w.reached)
      std::printf("  wp %-3zu   reached at t = %8.2f s, closest %.2f m%s\n", k, w.t, w.closest,
                  src.c_str());
    else
      std::printf("  wp %-3zu   missed,                 closest %.2f m%s\n", k, w.closest,
                  src.c_str());
  }
}

void print_summary(const Scenario& s, const RunArtifacts& run) {
  const RunResult& r = run.result;
  std::printf("scenario   %s\ncontroller %s\nstatus     %s", s.name.c_str(), run.controller.c_str(),
              run_status_name(r.status));
  if (r.status == RunStatus::diverged)
    std::printf(" at t = %.3f s (%s)", r.t_end, r.reason.c_str());
  if (r.status == RunStatus::mission_complete) std::printf(" at t = %.3f s", r.mission_time);
  if (r.status == RunStatus::mission_incomplete)
    std::printf(" by t = %.3f s (the duration%s)", r.t_end, s.duration_auto ? "_cap" : "");
  // A run in which the controller faulted is never a plain "ok".
  if (r.fault_periods > 0)
    std::printf(
        "%s: safe command in %ld of %ld periods, the first at t = %.3f s, %ld in the last "
        "%.0f %%",
        controlled(r.status) ? ", with faults" : "", r.fault_periods, r.periods, r.first_fault_t,
        r.fault_periods_tail, 100.0 * kFaultedTail);
  std::printf("\n");
  if (!run.warnings.empty())
    std::printf("warnings   %zu (stderr, summary.json)\n", run.warnings.size());
  if (!r.waypoints.empty()) print_mission(s, r);
  for (const auto& [name, v] : metric_list(run.result.metrics)) {
    if (std::isnan(v))
      std::printf("  %-26s never\n", name.c_str());
    else
      std::printf("  %-26s %.6g\n", name.c_str(), v);
  }
  if (run.result.monitor)
    std::printf("  %-26s %.6g -> %.6g (max %.6g)\n", "lyapunov_V", run.result.monitor->initial,
                run.result.monitor->final, run.result.monitor->max);
}

/// Step-size and path-fit warnings, printed before a run starts (they are in summary.json too).
void print_warnings(const Scenario& s, const std::string& type, const std::string& prefix = "") {
  std::vector<std::string> warnings, kinds;
  add_pre_run_warnings(s, type, warnings, kinds);
  for (const auto& w : warnings) std::fprintf(stderr, "warning: %s%s\n", prefix.c_str(), w.c_str());
}

/// `text` as one word for a POSIX shell: as is when it is safe, else in single quotes.
std::string shell_quoted(const std::string& text) {
  const bool safe = !text.empty() && text.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789_-./+=:,@%") == std::string::npos;
  if (safe) return text;
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Names `coxswain keys` prints a table for: every controller type, and the guidance section.
std::vector<std::string> keys_tables() {
  std::vector<std::string> t = controller_types();
  t.emplace_back("guidance");
  t.emplace_back("speed");
  t.emplace_back("vessel");
  t.emplace_back("otter");
  t.emplace_back("navigation");
  for (const char* w : {"wind", "waves", "vessel-wind", "hull"}) t.emplace_back(w);
  return t;
}

// ---------------------------------------------------------------- campaign

/// The default --out of a replay: DIR/replay-INDEX.
std::string replay_dir(const std::string& campaign_dir, std::uint64_t index) {
  return (fs::path(campaign_dir) / ("replay-" + std::to_string(index))).string();
}

/// The first failed runs of a campaign, each with the command that replays it.
void print_failures(const CampaignResult& r, const std::string& dir) {
  const std::uint64_t failed = r.counts.faulted + r.counts.diverged + r.counts.invalid;
  if (r.failures.empty()) return;
  std::fprintf(stderr, "failed runs (%llu%s):\n", static_cast<unsigned long long>(failed),
               failed > r.failures.size() ? ", the first listed" : "");
  for (const auto& f : r.failures) {
    std::string first_line = f.message.substr(0, f.message.find('\n'));
    std::fprintf(stderr,
                 "  run %llu %s: %s\n    replay: coxswain campaign %s --replay %llu --out %s\n",
                 static_cast<unsigned long long>(f.index), f.status.c_str(), first_line.c_str(),
                 shell_quoted(dir).c_str(), static_cast<unsigned long long>(f.index),
                 shell_quoted(replay_dir(dir, f.index)).c_str());
  }
}

/// `coxswain campaign DIR --replay INDEX [--out RUNDIR] [--force]`.
int run_replay_command(const std::string& dir, std::uint64_t index, const std::string& out,
                       bool force) {
  ReplayOptions o;
  o.campaign_dir = dir;
  o.index = index;
  o.out_dir = out.empty() ? replay_dir(dir, index) : out;
  o.force = force;
  o.stop = &g_stop;
  install_stop_handlers();
  const ReplayResult r = replay_campaign_run(o);
  std::printf("replay     run %llu of %s\n", static_cast<unsigned long long>(index), dir.c_str());
  for (std::size_t k = 0; k < r.values.values.size(); ++k)
    std::printf("  %-26s %s\n", r.plan.columns[1 + k].c_str(), r.values.values[k].c_str());
  for (std::size_t i = 0; i < r.run.warnings.size(); ++i)
    std::fprintf(stderr, "warning: %s\n", r.run.warnings[i].c_str());
  print_summary(r.scenario, r.run);
  if (!r.recorded)
    std::printf("runs.csv   has no row %llu yet (the campaign was stopped before it)\n",
                static_cast<unsigned long long>(index));
  else if (r.matches())
    std::printf("runs.csv   row %llu reproduced bit for bit\n",
                static_cast<unsigned long long>(index));
  else
    std::fprintf(stderr,
                 "warning: the replay differs from row %llu of %s/runs.csv (another build of "
                 "coxswain?)\n  runs.csv: %s\n  replay:   %s\n",
                 static_cast<unsigned long long>(index), dir.c_str(), r.recorded->c_str(),
                 r.replayed.c_str());
  std::printf("written    %s/timeseries.csv, %s/summary.json\n", o.out_dir.c_str(),
              o.out_dir.c_str());
  return exit_code(r.run.result.status);
}

struct CampaignArgs {
  std::string scenario, out_dir;
  std::vector<std::string> sets;
  std::string runs, seed, threads_text = "0", replay;  // converted by integer_option()
  int threads = 0;
  bool runs_given = false, seed_given = false, resume = false, quiet = false, force = false;
};

int run_campaign_command(int argc, char** argv, const CampaignArgs& a) {
  return ranked_command(
      argc, argv, a.quiet, [&](CampaignTransport* transport, ProgressBar& bar, bool primary) {
        CampaignOptions opt;
        opt.scenario = a.scenario;
        opt.overrides = a.sets;
        if (a.runs_given)
          opt.runs = integer_option(a.runs, "--runs", 1, 1000000000000LL, "runs per grid point");
        if (a.seed_given) opt.seed = unsigned_option(a.seed, "--seed", "the campaign's seed");
        set_job_options(opt, a, "out/campaign", transport);
        opt.threads = a.threads;
        opt.progress = [&bar](const CampaignProgress& p) {
          bar.update({p.total, p.done, p.done_now, p.todo_now, p.faulted, p.diverged, p.invalid});
        };
        install_stop_handlers();
        const CampaignResult r = run_campaign(opt);
        bar.finish();
        if (primary) {
          const CampaignPlan& p = r.plan;
          std::printf("campaign   %s: %llu runs (%llu grid point%s x %llu), seed %llu\n",
                      p.name.c_str(), static_cast<unsigned long long>(p.total_runs),
                      static_cast<unsigned long long>(p.grid_points), p.grid_points == 1 ? "" : "s",
                      static_cast<unsigned long long>(p.runs_per_point),
                      static_cast<unsigned long long>(p.seed));
          std::printf(
              "runs       %llu done (%llu resumed): ok %llu, faulted %llu, diverged %llu, invalid "
              "%llu\n",
              static_cast<unsigned long long>(r.counts.done),
              static_cast<unsigned long long>(r.resumed),
              static_cast<unsigned long long>(r.counts.ok),
              static_cast<unsigned long long>(r.counts.faulted),
              static_cast<unsigned long long>(r.counts.diverged),
              static_cast<unsigned long long>(r.counts.invalid));
          if (!r.warned.empty()) {
            std::printf("warnings  ");
            for (std::size_t i = 0; i < r.warned.size(); ++i)
              std::printf("%s %s in %llu run%s", i ? "," : "", r.warned[i].first.c_str(),
                          static_cast<unsigned long long>(r.warned[i].second),
                          r.warned[i].second == 1 ? "" : "s");
            std::printf("\n");
          }
          std::printf("written    %s/runs.csv, %s/campaign.json\n", opt.out_dir.c_str(),
                      opt.out_dir.c_str());
          for (const auto& m : r.messages) std::fprintf(stderr, "invalid %s\n", m.c_str());
          print_failures(r, opt.out_dir);
          if (!r.complete)
            std::fprintf(stderr, "stopped: %llu of %llu runs done; complete them with --resume\n",
                         static_cast<unsigned long long>(r.counts.done),
                         static_cast<unsigned long long>(r.counts.total));
        }
        if (!r.complete) return g_signal ? 128 + g_signal : 1;
        if (r.counts.invalid) return kInvalid;
        if (r.counts.diverged) return kDiverged;
        return r.counts.faulted ? kFaulted : kOk;
      });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coxswain: path following of underactuated USVs (AFTC, ANNC, LOS-PID)"};
  app.set_version_flag("--version", std::string("coxswain ") + COXSWAIN_VERSION_STRING);
  app.require_subcommand(1);

  std::string scenario_arg = "paper/straight-weak", out_dir, controller,
              controllers = "aftc,annc,los-pid";
  std::vector<std::string> sets;
  bool force = false, no_figures = false, defaults = false;
  std::string duration_text;  // converted by positive_option()
  // An empty scenario file is refused (docs/scenarios.md); the defaults are asked for by name.
  const char* defaults_help = "use the built-in defaults (every key at its default) as SCENARIO";

  auto* run = app.add_subcommand("run", "run one scenario and print its metrics");
  auto* run_scenario_opt = run->add_option(
      "scenario", scenario_arg, "scenario file or shipped name (default paper/straight-weak)");
  run->add_flag("--defaults", defaults, defaults_help)->excludes(run_scenario_opt);
  add_out_option(*run, out_dir, "write timeseries.csv and summary.json into DIR");
  run->add_option("--controller", controller, "override the scenario's controller type")
      ->check(CLI::IsMember(controller_types()));
  run->add_option("--set", sets, "override a scalar: dotted.key=value (repeatable)");
  run->add_flag("--force", force, "overwrite earlier results in --out");
  bool with_report = false;
  const char* report_help = "also write DIR/report.html, the interactive report (needs --out)";
  run->add_flag("--report", with_report, report_help)->needs("--out");

  auto* validate = app.add_subcommand("validate", "check a scenario and report every error");
  auto* validate_scenario_opt =
      validate->add_option("scenario", scenario_arg, "scenario file or shipped name");
  validate->add_flag("--defaults", defaults, defaults_help)->excludes(validate_scenario_opt);
  validate->add_option("--set", sets, "override a scalar: dotted.key=value (repeatable)");

  auto* compare = app.add_subcommand("compare", "run one scenario under several controllers");
  auto* compare_scenario_opt =
      compare->add_option("scenario", scenario_arg, "scenario file or shipped name");
  compare->add_flag("--defaults", defaults, defaults_help)->excludes(compare_scenario_opt);
  compare->add_option("--controllers", controllers,
                      "comma-separated list (default aftc,annc,los-pid)");
  add_out_option(*compare, out_dir, "write compare.json, compare.md and DIR/<controller>/");
  compare->add_option("--set", sets, "override a scalar: dotted.key=value (repeatable)");
  compare->add_flag("--force", force, "overwrite earlier results in --out");
  compare->add_flag("--report", with_report, report_help)->needs("--out");

  auto* reproduce =
      app.add_subcommand("reproduce", "the paper's four cases, Tables 1-4 and Figures 4-7");
  out_dir = "";
  add_out_option(*reproduce, out_dir, "output directory (default out/reproduce)");
  reproduce->add_flag("--no-figures", no_figures, "skip the PNG figures");
  auto* duration_opt = reproduce->add_option("--duration", duration_text,
                                             "shorten every case to this many seconds (tests)");
  reproduce->add_flag("--force", force, "overwrite earlier results in --out");

  auto* plot = app.add_subcommand(
      "plot", "render the figures of a run, compare, reproduce, campaign or tune directory");
  std::string plot_dir;
  plot->add_option("dir", plot_dir, "output directory of run, compare, reproduce, campaign or tune")
      ->required();

  auto* report_cmd = app.add_subcommand(
      "report",
      "write DIR/report.html: the interactive page of a run, compare, campaign, field "
      "or tune directory");
  std::string report_dir;
  report_cmd
      ->add_option("dir", report_dir, "output directory of run, compare, campaign, field or tune")
      ->required();

  auto* list = app.add_subcommand("list", "list the shipped scenarios");

  auto* keys =
      app.add_subcommand("keys", "print a controller's parameters (key, default, unit, range)");
  std::string keys_type = "aftc";
  keys->add_option("controller", keys_type,
                   "aftc, annc or los-pid, guidance (the keys of controller.<type>.guidance), "
                   "speed (controller.speed), vessel (the general model's terms), otter "
                   "(vessel.otter), navigation (the navigation filter), wind (environment.wind), "
                   "waves (environment.waves), vessel-wind (vessel.wind) or hull (vessel.hull)")
      ->check(CLI::IsMember(keys_tables()));
  std::string keys_resolved;
  auto* keys_resolved_opt = keys->add_option(
      "--resolved", keys_resolved,
      "aftc only: every key's value resolved for SCENARIO (a file or a shipped name) and the "
      "rule that set it");

  CampaignArgs ca;
  auto* campaign = app.add_subcommand(
      "campaign", "Monte Carlo runs and sweeps from the scenario's campaign section");
  campaign
      ->add_option("scenario", ca.scenario,
                   "scenario file or shipped name; with --replay, the campaign's --out DIR")
      ->required();
  auto* runs_opt =
      campaign->add_option("--runs", ca.runs, "runs per grid point (default: the section's runs)");
  auto* seed_opt =
      campaign->add_option("--seed", ca.seed, "seed (default: the section's seed, else 1)");
  campaign->add_option("--threads", ca.threads_text, "worker threads (default: one per core)");
  add_out_option(*campaign, ca.out_dir, "output directory (default out/campaign)");
  campaign->add_option("--set", ca.sets,
                       "override a scalar for every run: dotted.key=value (repeatable)");
  campaign->add_flag("--resume", ca.resume, "complete the interrupted campaign in --out");
  campaign->add_flag("--quiet", ca.quiet, "no progress bar");
  campaign->add_flag("--force", ca.force,
                     "overwrite earlier results in --out; allow a grid above the cap");
  auto* replay_opt = campaign->add_option(
      "--replay", ca.replay,
      "rerun run INDEX of the campaign in DIR with exactly its values: timeseries.csv and "
      "summary.json into --out (default DIR/replay-INDEX)");
  for (auto* o : {runs_opt, seed_opt}) replay_opt->excludes(o);
  for (const char* name : {"--threads", "--set", "--resume", "--quiet"})
    replay_opt->excludes(campaign->get_option(name));

  FieldArgs fa;
  auto* field = add_field_command(app, fa);
  field->add_flag("--report", with_report, "also write DIR/report.html, the interactive report");
  campaign->add_flag("--report", with_report, "also write DIR/report.html, the interactive report");
  TuneArgs ta;
  auto* tune = add_tune_command(app, ta);
  tune->add_flag("--report", with_report, "also write DIR/report.html, the interactive report");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kInvalid;
  }

  // SCENARIO or --defaults; validate and compare need one of them.
  auto load = [&](const CLI::Option* scenario_opt, const char* command, bool required) {
    if (defaults) return default_scenario(sets);
    if (required && scenario_opt->count() == 0)
      throw ScenarioError(
          {{command, 0, 0, "", "expected a SCENARIO (a file or a shipped name) or --defaults"}});
    return load_scenario(scenario_arg, sets);
  };

  try {
    if (*list) {
      for (const auto& n : shipped_scenarios()) std::printf("%s\n", n.c_str());
      return kOk;
    }
    if (*plot) return run_plot(plot_dir);
    if (*report_cmd) return run_report(report_dir);
    if (*keys && keys_resolved_opt->count() > 0) {
      if (keys_type != "aftc")
        throw ScenarioError({{"--resolved", 0, 0, "",
                              "expected the controller aftc (the only one with auto rules), got '" +
                                  keys_type + "'"}});
      const Scenario s = load_scenario(keys_resolved, sets);
      std::printf("%s", resolved_table_markdown(s).c_str());
      return kOk;
    }
    if (*keys) {
      std::printf("%s", parameter_table_markdown(keys_type).c_str());
      return kOk;
    }
    if (*campaign && replay_opt->count() > 0)
      return run_replay_command(
          ca.scenario, unsigned_option(ca.replay, "--replay", "a run index of the campaign"),
          ca.out_dir, ca.force);
    // --report: the page of what was written, on the first rank, once the outputs are complete.
    auto then_report = [&](int code, const std::string& dir) {
      if (!with_report || launcher_rank() != 0) return code;
      if (code != kOk && code != kDiverged && code != kFaulted) return code;
      const int rc = run_report(dir);
      return rc != kOk ? rc : code;
    };
    if (*field) return then_report(run_field_command(argc, argv, fa), field_out_dir(fa));
    if (*tune)
      return then_report(run_tune_command(argc, argv, ta),
                         ta.out_dir.empty() ? "out/tune" : ta.out_dir);
    if (*campaign) {
      ca.runs_given = runs_opt->count() > 0;
      ca.seed_given = seed_opt->count() > 0;
      ca.threads = static_cast<int>(
          integer_option(ca.threads_text, "--threads", 0, kMaxThreads, "0: one per core"));
      return then_report(run_campaign_command(argc, argv, ca),
                         ca.out_dir.empty() ? "out/campaign" : ca.out_dir);
    }
    if (*validate) {
      const Scenario s = load(validate_scenario_opt, "validate", true);
      check_run(s);  // what run would refuse: the controller's gains, the record's size
      print_warnings(s, "");
      std::printf("%s: ok (%s, controller %s)\n", s.file.c_str(), s.name.c_str(),
                  s.controller.type.c_str());
      return kOk;
    }
    if (*run) {
      const Scenario s = load(run_scenario_opt, "run", false);
      check_run(s, controller, s.output.stream && !out_dir.empty());
      print_warnings(s, controller);
      install_stop_handlers();
      if (!out_dir.empty())
        prepare_output_dir(out_dir,
                           {"timeseries.csv", "summary.json", "track.geojson", "track.gpx"}, force);
      const RunArtifacts r = run_scenario(s, controller, out_dir, &g_stop);
      print_run_warnings(r);
      print_summary(s, r);
      if (with_report) {
        const int rc = run_report(out_dir);
        if (rc != kOk) return rc;
      }
      return exit_code(r.result.status);
    }
    if (*compare) {
      const Scenario s = load(compare_scenario_opt, "compare", true);
      const auto types = split_list(controllers);
      if (types.empty())
        throw ScenarioError({{"--controllers", 0, 0, "", "expected at least one controller"}});
      for (const auto& t : types)
        if (std::find(controller_types().begin(), controller_types().end(), t) ==
            controller_types().end())
          throw ScenarioError({{"--controllers", 0, 0, "",
                                "unknown controller '" + t + "' (aftc, annc, los-pid)"}});
      for (const auto& t : types) check_run(s, t, s.output.stream && !out_dir.empty());
      for (const auto& t : types) print_warnings(s, t, t + ": ");
      install_stop_handlers();
      if (!out_dir.empty()) prepare_output_dir(out_dir, {"compare.json", "compare.md"}, force);
      const CompareResult c = compare_controllers(s, types, out_dir, &g_stop);
      for (const auto& r : c.runs) print_run_warnings(r, r.controller + ": ");
      std::printf("%s", c.markdown.c_str());
      bool diverged = false, faulted = false, incomplete = false;
      for (const auto& r : c.runs) {
        diverged = diverged || r.result.status == RunStatus::diverged;
        faulted = faulted || r.result.status == RunStatus::faulted;
        incomplete = incomplete || r.result.status == RunStatus::mission_incomplete;
      }
      if (with_report) {
        const int rc = run_report(out_dir);
        if (rc != kOk) return rc;
      }
      return diverged ? kDiverged : faulted ? kFaulted : incomplete ? kMissionIncomplete : kOk;
    }
    if (*reproduce) {
      ReproduceOptions opt;
      opt.out_dir = out_dir.empty() ? "out/reproduce" : out_dir;
      if (duration_opt->count() > 0)
        opt.duration_override = positive_option(duration_text, "--duration", "seconds");
      opt.stop = &g_stop;
      check_reproduce(opt);
      install_stop_handlers();
      prepare_output_dir(opt.out_dir, {"tables.json", "tables.md"}, force);
      const ReproduceResult r = reproduce_paper(opt);
      std::printf("%s", r.markdown.c_str());
      std::printf("\nwritten: %s/tables.md, %s/tables.json\n", opt.out_dir.c_str(),
                  opt.out_dir.c_str());
      int code = r.all_ok ? kOk : kDiverged;
      if (!no_figures) {
        const int rc = run_plot(opt.out_dir);
        if (rc != kOk) return rc;
        std::printf("figures: %s/figures/<case>/*.png\n", opt.out_dir.c_str());
      }
      return code;
    }
  } catch (...) {
    return report(std::current_exception());
  }
  return kInvalid;
}
