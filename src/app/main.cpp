// coxswain: the command-line tool. Thin: parses arguments, calls the library, maps outcomes to
// exit codes (0 ok, 2 invalid input or usage, 3 simulation diverged, 4 output error).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "coxswain/experiment/output.hpp"
#include "coxswain/experiment/reproduce.hpp"
#include "coxswain/experiment/run.hpp"
#include "coxswain/scenario/scenario.hpp"

namespace fs = std::filesystem;
using namespace coxswain;

namespace {

constexpr int kOk = 0, kInvalid = 2, kDiverged = 3, kOutputError = 4;

void print_summary(const Scenario& s, const RunArtifacts& run) {
  std::printf("scenario   %s\ncontroller %s\nstatus     %s", s.name.c_str(), run.controller.c_str(),
              run.result.status == RunStatus::ok ? "ok" : "diverged");
  if (run.result.status == RunStatus::diverged)
    std::printf(" at t = %.3f s (%s)", run.result.t_end, run.result.reason.c_str());
  std::printf("\n");
  for (const auto& [name, v] : metric_list(run.result.metrics)) {
    if (std::isnan(v)) std::printf("  %-26s never\n", name.c_str());
    else std::printf("  %-26s %.6g\n", name.c_str(), v);
  }
  if (run.result.monitor)
    std::printf("  %-26s %.6g -> %.6g (max %.6g)\n", "lyapunov_V", run.result.monitor->initial,
                run.result.monitor->final, run.result.monitor->max);
  for (const auto& w : run.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

/// The plotting script: $COXSWAIN_PLOT_SCRIPT, the source tree, or the install prefix.
std::string plot_script() {
  if (const char* env = std::getenv("COXSWAIN_PLOT_SCRIPT")) return env;
  for (const char* dir : {COXSWAIN_SCRIPT_DIR, COXSWAIN_INSTALLED_SCRIPT_DIR}) {
    fs::path p = fs::path(dir) / "coxswain_plot.py";
    if (fs::exists(p)) return p.string();
  }
  return "";
}

int run_plot(const std::string& dir) {
  const std::string script = plot_script();
  if (script.empty()) {
    std::fprintf(stderr, "error: the plotting script coxswain_plot.py was not found\n");
    return kOutputError;
  }
  // Debian's interpreter sees python3-matplotlib; the first python3 on PATH may not.
  const char* py = std::getenv("COXSWAIN_PYTHON");
  const std::string python = py ? py : (fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3");
  std::string cmd = "'" + python + "' '" + script + "' '" + dir + "'";
  const int rc = std::system(cmd.c_str());
  if (rc == -1) return kOutputError;
  const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : kOutputError;
  return code == 0 ? kOk : (code == 2 ? kInvalid : kOutputError);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coxswain: path following of underactuated USVs (AFTC, ANNC, LOS-PID)"};
  app.set_version_flag("--version", std::string("coxswain ") + COXSWAIN_VERSION_STRING);
  app.require_subcommand(1);

  std::string scenario_arg = "paper/straight-weak", out_dir, controller, controllers = "aftc,annc,los-pid";
  std::vector<std::string> sets;
  bool force = false, no_figures = false;
  double duration = 0.0;

  auto* run = app.add_subcommand("run", "run one scenario and print its metrics");
  run->add_option("scenario", scenario_arg, "scenario file or shipped name (default paper/straight-weak)");
  run->add_option("--out", out_dir, "write timeseries.csv and summary.json into DIR");
  run->add_option("--controller", controller, "override the scenario's controller type")
      ->check(CLI::IsMember(controller_types()));
  run->add_option("--set", sets, "override a scalar: dotted.key=value (repeatable)");
  run->add_flag("--force", force, "overwrite earlier results in --out");

  auto* validate = app.add_subcommand("validate", "check a scenario and report every error");
  validate->add_option("scenario", scenario_arg, "scenario file or shipped name")->required();
  validate->add_option("--set", sets, "override a scalar: dotted.key=value (repeatable)");

  auto* compare = app.add_subcommand("compare", "run one scenario under several controllers");
  compare->add_option("scenario", scenario_arg, "scenario file or shipped name")->required();
  compare->add_option("--controllers", controllers, "comma-separated list (default aftc,annc,los-pid)");
  compare->add_option("--out", out_dir, "write compare.json, compare.md and DIR/<controller>/");
  compare->add_option("--set", sets, "override a scalar: dotted.key=value (repeatable)");
  compare->add_flag("--force", force, "overwrite earlier results in --out");

  auto* reproduce = app.add_subcommand("reproduce", "the paper's four cases, Tables 1-4 and Figures 4-7");
  out_dir = "";
  reproduce->add_option("--out", out_dir, "output directory (default out/reproduce)");
  reproduce->add_flag("--no-figures", no_figures, "skip the PNG figures");
  reproduce->add_option("--duration", duration, "shorten every case to this many seconds (tests)")
      ->check(CLI::PositiveNumber);
  reproduce->add_flag("--force", force, "overwrite earlier results in --out");

  auto* plot = app.add_subcommand("plot", "render the figure panels of a run/compare/reproduce directory");
  std::string plot_dir;
  plot->add_option("dir", plot_dir, "output directory of run, compare or reproduce")->required();

  auto* list = app.add_subcommand("list", "list the shipped scenarios");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kInvalid;
  }

  try {
    if (*list) {
      for (const auto& n : shipped_scenarios()) std::printf("%s\n", n.c_str());
      return kOk;
    }
    if (*plot) return run_plot(plot_dir);
    if (*validate) {
      const Scenario s = load_scenario(scenario_arg, sets);
      (void)make_controller(s);  // controller parameters are checked when it is built
      std::printf("%s: ok (%s, controller %s)\n", s.file.c_str(), s.name.c_str(),
                  s.controller.type.c_str());
      return kOk;
    }
    if (*run) {
      const Scenario s = load_scenario(scenario_arg, sets);
      if (!out_dir.empty()) prepare_output_dir(out_dir, {"timeseries.csv", "summary.json"}, force);
      const RunArtifacts r = run_scenario(s, controller, out_dir);
      print_summary(s, r);
      return r.result.status == RunStatus::ok ? kOk : kDiverged;
    }
    if (*compare) {
      const Scenario s = load_scenario(scenario_arg, sets);
      const auto types = split_list(controllers);
      if (types.empty()) throw ScenarioError({{"--controllers", 0, 0, "", "expected at least one controller"}});
      for (const auto& t : types)
        if (std::find(controller_types().begin(), controller_types().end(), t) == controller_types().end())
          throw ScenarioError({{"--controllers", 0, 0, "", "unknown controller '" + t + "' (aftc, annc, los-pid)"}});
      if (!out_dir.empty()) prepare_output_dir(out_dir, {"compare.json", "compare.md"}, force);
      const CompareResult c = compare_controllers(s, types, out_dir);
      std::printf("%s", c.markdown.c_str());
      bool diverged = false;
      for (const auto& r : c.runs) diverged = diverged || r.result.status != RunStatus::ok;
      return diverged ? kDiverged : kOk;
    }
    if (*reproduce) {
      ReproduceOptions opt;
      opt.out_dir = out_dir.empty() ? "out/reproduce" : out_dir;
      opt.duration_override = duration;
      prepare_output_dir(opt.out_dir, {"tables.json", "tables.md"}, force);
      const ReproduceResult r = reproduce_paper(opt);
      std::printf("%s", r.markdown.c_str());
      std::printf("\nwritten: %s/tables.md, %s/tables.json\n", opt.out_dir.c_str(), opt.out_dir.c_str());
      int code = r.all_ok ? kOk : kDiverged;
      if (!no_figures) {
        const int rc = run_plot(opt.out_dir);
        if (rc != kOk) return rc;
        std::printf("figures: %s/figures/<case>/*.png\n", opt.out_dir.c_str());
      }
      return code;
    }
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kInvalid;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kOutputError;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kInvalid;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kOutputError;
  }
  return kInvalid;
}
