// Hostile input, end to end through the CLI (docs/reliability.md, "Hostile input"): every class of
// bad input ends with exit code 2, a message naming the file, the key and what was expected, no
// library text and nothing written; SIGINT and SIGTERM stop long work within a second.
//   HostileNumbers        values that overflow after their unit conversion, or that put the run
//                         beyond its bounds or its integrator's reach at t = 0
//   HostileDuplicates     a key given twice in YAML, JSON (.plan, the lock file) or a CSV header
//   HostileCaps           allocations sized by the input, refused before they are made
//   HostileCancel         SIGTERM and SIGINT during runs, batteries, campaigns and tuning
//   HostileNormalisation  inputs that were silently changed into others
//   HostileDomains        a campaign axis whose draws a key cannot take
//   HostileMessages       long values, byte-order marks, NUL bytes, follow-on errors, hidden caps
//   HostileOutputs        no output folder before the input is known to be good
//   HostileReaders        inputs the fuzzers found
//   HostileGeodesy        the flat-earth frame's validity
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "cli_helpers.hpp"
#include "coxswain/control/aftc.hpp"
#include "coxswain/filter/tracking_differentiator.hpp"
#include "coxswain/path/flat_earth.hpp"
#include "coxswain/scenario/scenario.hpp"

using namespace coxswain;
using namespace coxswain::test;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const char* kBase = R"(name: base
duration: 5
control_period: 0.01
path:
  type: straight
controller:
  type: los-pid
)";

bool has(const std::string& text, const std::string& fragment) {
  return text.find(fragment) != std::string::npos;
}

/// No library's text, and no "internal error": the message is coxswain's own.
void expect_own_words(const std::string& err) {
  for (const char* f : {"internal error", "json.exception", "yaml-cpp", "bad_alloc", "stoul",
                        "basic_string", "out of memory", "terminate called"})
    EXPECT_FALSE(has(err, f)) << "'" << f << "' in: " << err;
}

struct Expect {
  int code = 2;
  std::vector<std::string> fragments;
};

/// Runs the CLI; checks the exit code, the fragments, coxswain's own words and, with `out`, that
/// nothing was created there.
Exit check(const std::vector<std::string>& args, const fs::path& work, const std::string& tag,
           const Expect& e, const fs::path& out = {}, ChildOptions opt = {}) {
  SCOPED_TRACE(tag);
  const Exit x = run(args, work, tag, opt, std::chrono::seconds(120));
  EXPECT_FALSE(x.timed_out);
  EXPECT_EQ(x.code, e.code) << x.err;
  for (const auto& f : e.fragments)
    EXPECT_TRUE(has(x.err, f)) << "missing '" << f << "' in " << x.err;
  expect_own_words(x.err);
  if (!out.empty()) {
    EXPECT_FALSE(fs::exists(out)) << out << " was created";
  }
  return x;
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

/// battery.yaml in `work`: a field battery of one case on kBase, of `vessel` on a 50 m `path`.
fs::path one_case_battery(const fs::path& work, const std::string& vessel,
                          const std::string& path) {
  return write(work, "battery.yaml",
               std::string(kBase) + "field:\n  vessels: [" + vessel +
                   "]\n  paths: [{name: s, length: 50, path: " + path +
                   "}]\n  offsets: [0]\n  headings_deg: [0]\n  disturbances: [{name: none}]\n"
                   "  motions: [rest]\n  speed_factors: [1]\n");
}

/// Starts `coxswain ARGS`, waits `after` (the work under way), sends `sig` and returns how long
/// the process took to exit after it, with its exit.
std::pair<double, Exit> stop_after(const std::vector<std::string>& args, const fs::path& work,
                                   const std::string& tag, int sig,
                                   std::chrono::milliseconds after) {
  const Child c = spawn(args, work, tag);
  std::this_thread::sleep_for(after);
  EXPECT_FALSE(exited(c.pid)) << tag << ": ended before the signal; " << slurp(c.err.string());
  const auto sent = Clock::now();
  ::kill(c.pid, sig);
  const Exit x = wait_for(c, std::chrono::seconds(60));
  return {std::chrono::duration<double>(Clock::now() - sent).count(), x};
}

/// A plan from home (lat, lon) to a second waypoint "lat, lon", with `extra` members at the top.
std::string plan_text(const std::string& extra, const std::string& home = "63.44, 10.39",
                      const std::string& second = "63.441, 10.39") {
  return R"({"fileType": "Plan", )" + extra + R"("mission": {"plannedHomePosition": [)" + home +
         R"(, 0], "items": [
  {"type": "SimpleItem", "command": 16, "frame": 3, "params": [0, 5, 0, 0, )" +
         home + R"(, 0]},
  {"type": "SimpleItem", "command": 16, "frame": 3, "params": [0, 5, 0, 0, )" +
         second + R"(, 0]}]}}
)";
}

std::string mission_yaml(const std::string& file) {
  return "name: mission\nduration: 50\npath:\n  type: mission\n  file: " + file +
         "\ncontroller:\n  type: los-pid\n";
}

}  // namespace

// ================================================================== HostileNumbers

// An angle in degrees is checked after its conversion to radians: 1e308 deg is 1.7e306 rad, and
// its product with pi overflows on the way. Refused at load (validate), with the key and the
// range of the degrees key.
TEST(HostileNumbers, DegreesAreRangeCheckedAfterTheirConversion) {
  const fs::path work = scratch_dir("hostile_degrees");
  const fs::path base = write(work, "base.yaml", kBase);
  for (const char* key :
       {"initial_state.psi_deg", "path.heading_deg", "environment.current.direction_deg"}) {
    check({"validate", base.string(), "--set", std::string(key) + "=1e308"}, work, key,
          {2, {base.string(), key, "found '1e308'", "(deg)"}});
  }
  check({"validate", base.string(), "--set", "path.type=circle", "--set",
         "path.start_angle_deg=-1e300"},
        work, "start_angle_deg", {2, {"path.start_angle_deg", "(deg)"}});
  // The navigation section's angular noises in degrees: the same check, and `auto` stays auto.
  const std::vector<std::string> sensors = {"--set", "sensors.preset=gnss-compass"};
  std::vector<std::string> args = {"validate", base.string(), "--set",
                                   "navigation.heading_sd_deg=1e308"};
  args.insert(args.end(), sensors.begin(), sensors.end());
  check(args, work, "heading_sd_deg", {2, {base.string(), "navigation.heading_sd_deg", "(deg)"}});
  args[3] = "navigation.heading_sd_deg=auto";
  check(args, work, "heading_sd_deg auto", {0, {}});
  // A horizon beyond its range is refused as such (its count of periods would not fit a long).
  args[3] = "navigation.horizon=1e300";
  check(args, work, "horizon", {2, {"navigation.horizon", "found '1e300'", "[0, 60]"}});
}

// A run can only diverge through its dynamics: an initial state already beyond output.bounds, a
// current faster than the speed bound, or a plant whose time constants the integration step
// cannot resolve are the input's fault, refused at load with the key.
TEST(HostileNumbers, WhatDivergesAtTheStartIsRefusedAtLoad) {
  const fs::path work = scratch_dir("hostile_start");
  const fs::path base = write(work, "base.yaml", kBase);
  struct Case {
    std::string set;
    std::vector<std::string> fragments;
  };
  const std::vector<Case> cases = {
      {"initial_state.x=1e300", {"initial_state.x", "output.bounds.max_position"}},
      {"initial_state.u=1e300", {"initial_state.u", "output.bounds.max_speed"}},
      {"initial_state.r=1e300", {"initial_state.r", "output.bounds.max_yaw_rate"}},
      {"environment.current.speed=1e300", {"environment.current.speed", "max_speed"}},
      {"vessel.m11=1e-300", {"vessel.m11", "integrator.substeps"}},
      {"vessel.d11=1e300", {"vessel.d11", "integrator.substeps"}},
      {"vessel.deviation.k_v=1e300", {"vessel.deviation.k_v", "integrator.substeps"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    std::vector<std::string> frag = cases[i].fragments;
    frag.push_back(base.string());
    check({"validate", base.string(), "--set", cases[i].set}, work, cases[i].set, {2, frag});
    check({"run", base.string(), "--set", cases[i].set, "--out", (work / "o").string()}, work,
          "run " + cases[i].set, {2, frag}, work / "o");
  }
}

// A JSON number beyond a double (even in a field the reader ignores) is located and refused, not
// reported as the JSON library's overflow.
TEST(HostileNumbers, JsonNumberBeyondADoubleIsLocated) {
  const fs::path work = scratch_dir("hostile_json_number");
  write(work, "big.plan", plan_text(R"("ignored": 1e999, )"));
  const fs::path s = write(work, "s.yaml", mission_yaml("big.plan"));
  check({"validate", s.string()}, work, "plan", {2, {"big.plan:1:", "1e999", "double"}});
  check({"run", s.string(), "--out", (work / "o").string()}, work, "plan run",
        {2, {"big.plan:1:", "1e999"}}, work / "o");
}

// validate says ok only where run would start: the in-memory record's cap and the controllers'
// refusals are checked by both.
TEST(HostileNumbers, ValidateRefusesWhatRunRefuses) {
  const fs::path work = scratch_dir("hostile_validate");
  check({"validate", "paper/straight-weak", "--set", "duration=1e7"}, work, "record",
        {2, {"output.record_every", "GB"}});
  check({"validate", "paper/straight-weak", "--set", "controller.aftc.iota1=1000"}, work, "iota1",
        {2, {"controller.aftc", "iota1"}});
}

// ================================================================== HostileDuplicates

TEST(HostileDuplicates, YamlKeyGivenTwiceIsAnError) {
  const fs::path work = scratch_dir("hostile_dup_yaml");
  const fs::path top = write(work, "top.yaml", std::string(kBase) + "duration: 7\n");
  check({"validate", top.string()}, work, "top",
        {2, {top.string() + ":8:1: duration", "given twice", "line 2"}});
  const fs::path nested = write(work, "nested.yaml", "vessel:\n  m11: 30\n  d11: 5\n  m11: 40\n");
  check({"validate", nested.string()}, work, "nested",
        {2, {nested.string() + ":4:3: vessel.m11", "given twice", "line 2"}});
  const fs::path nav = write(work, "nav.yaml",
                             std::string(kBase) +
                                 "sensors:\n  preset: gnss-compass\nnavigation:\n  gnss_sd: 1\n"
                                 "  horizon: 1\n  gnss_sd: 2\n");
  check({"validate", nav.string()}, work, "navigation",
        {2, {nav.string() + ":13:3: navigation.gnss_sd", "given twice", "line 11"}});
  const fs::path base = write(work, "base.yaml", kBase);
  check({"validate", base.string(), "--set", "path={type: circle, radius: 5, radius: 9}"}, work,
        "set", {2, {"path.radius", "given twice", "--set"}});
  // A flow map inside a list (a tune SPEC's parameters).
  const fs::path spec = write(work, "spec.yaml",
                              "scenarios:\n  - {scenario: paper/straight-weak}\nparameters:\n"
                              "  - {key: controller.aftc.k_psi, min: 1, max: 2, min: 3}\n"
                              "objective: {terms: {iea_ye: 1}}\n");
  check({"tune", spec.string(), "--out", (work / "t").string()}, work, "spec",
        {2, {spec.string() + ":4:", "parameters.0.min", "given twice"}}, work / "t");
}

TEST(HostileDuplicates, JsonKeyGivenTwiceIsAnError) {
  const fs::path work = scratch_dir("hostile_dup_json");
  write(work, "dup.plan", plan_text(R"("fileType": "Plan", )"));
  const fs::path s = write(work, "s.yaml", mission_yaml("dup.plan"));
  check({"validate", s.string()}, work, "plan",
        {2, {"dup.plan: /fileType: key \"fileType\"", "given twice"}});

  // The campaign lock file: a key given twice is damage, not the last value.
  const fs::path c = write(work, "c.yaml",
                           std::string(kBase) +
                               "campaign:\n  runs: 2\n  vary:\n    "
                               "initial_state.y: {uniform: [0, 1]}\n");
  const fs::path out = work / "camp";
  check({"campaign", c.string(), "--out", out.string(), "--quiet"}, work, "campaign", {0, {}});
  std::string lock = slurp((out / "campaign.lock.json").string());
  const auto at = lock.find("\"seed\"");
  ASSERT_NE(at, std::string::npos);
  lock.insert(at, "\"seed\": 7,\n  ");
  write(out, "campaign.lock.json", lock);
  check({"campaign", c.string(), "--out", out.string(), "--resume", "--quiet"}, work, "lock",
        {2, {"campaign.lock.json: /seed", "given twice"}});
}

TEST(HostileDuplicates, CsvColumnGivenTwiceIsAnError) {
  const fs::path work = scratch_dir("hostile_dup_csv");
  write(work, "w.csv", "x,y,x\n0,0,5\n10,0,6\n20,5,7\n");
  const fs::path s = write(work, "s.yaml", mission_yaml("w.csv"));
  check({"validate", s.string()}, work, "csv", {2, {"w.csv:1:5:", "'x'", "given twice"}});
}

// The scripts that read an output folder (plot, report) keep the loaders' rules: a JSON key or a
// CSV column given twice is an error, as is a file that is not text; nothing is written.
TEST(HostileDuplicates, OutputFolderReadersRefuseWhatTheLoadersRefuse) {
  const fs::path work = scratch_dir("hostile_dup_outputs");
  const fs::path base = write(work, "base.yaml", kBase);
  const fs::path good = work / "good";
  check({"run", base.string(), "--out", good.string()}, work, "run", {0, {}});
  const std::string summary = slurp((good / "summary.json").string());
  const std::string series = slurp((good / "timeseries.csv").string());
  const auto damaged = [&](const std::string& name, const std::string& json,
                           const std::string& csv) {
    const fs::path d = work / name;
    fs::create_directories(d);
    write(d, "summary.json", json);
    write(d, "timeseries.csv", csv);
    return d;
  };
  const std::string header_t = series.substr(0, series.find(','));
  ASSERT_EQ(header_t, "t");
  const struct {
    const char* name;
    fs::path dir;
    std::vector<std::string> said;
  } cases[] = {
      {"json key",
       damaged("key", "{\"metrics\": {}, " + summary.substr(1), series),
       {"summary.json: key 'metrics' is given twice"}},
      {"csv column",
       damaged("column", summary, "t," + series),
       {"timeseries.csv: line 1: column 't' is given twice (columns 1 and 2)"}},
      {"nul",
       damaged("nul", summary, series.substr(0, 40) + std::string(1, '\0')),
       {"timeseries.csv: line", "NUL"}},
      {"not utf-8", damaged("latin", summary, series + "\xe9\n"), {"is not UTF-8 text"}},
  };
  for (const auto& c : cases) {
    for (const char* command : {"report", "plot"}) {
      SCOPED_TRACE(std::string(command) + ": " + c.name);
      check({command, c.dir.string()}, work, c.name, {2, c.said});
      EXPECT_FALSE(fs::exists(c.dir / "report.html"));
      EXPECT_FALSE(fs::exists(c.dir / "figures"));
    }
  }
}

// ================================================================== HostileCaps

// The sensor delay line holds every sample in flight, latency / control_period of them at one
// sample per period: checked against its cap when loading, before anything is allocated.
TEST(HostileCaps, SensorDelayLineIsCheckedBeforeItIsAllocated) {
  const fs::path work = scratch_dir("hostile_delay");
  const fs::path base = write(work, "base.yaml", kBase);
  ChildOptions two_gb;
  two_gb.max_memory = 2ull << 30;
  check({"run", base.string(), "--set", "control_period=1e-7", "--set", "duration=1e-6", "--set",
         "sensors.gnss.latency=60", "--out", (work / "o").string()},
        work, "latency", {2, {"sensors.gnss.latency", "samples in flight", "at most"}}, work / "o",
        two_gb);
}

// The navigation filter keeps a history over its fusion horizon, horizon / control_period
// periods of it (208 bytes each): checked against its cap when loading, before it is allocated.
TEST(HostileCaps, NavigationHistoryIsCheckedBeforeItIsAllocated) {
  const fs::path work = scratch_dir("hostile_horizon");
  const fs::path base = write(work, "base.yaml", kBase);
  ChildOptions two_gb;
  two_gb.max_memory = 2ull << 30;
  const std::vector<std::string> args = {
      "--set", "control_period=1e-6",         "--set", "duration=1e-5",
      "--set", "sensors.preset=gnss-compass", "--set", "navigation.horizon=60"};
  std::vector<std::string> run_args = {"run", base.string(), "--out", (work / "o").string()};
  run_args.insert(run_args.end(), args.begin(), args.end());
  check(run_args, work, "horizon",
        {2, {base.string(), "navigation.horizon", "6e+07 periods", "at most 1000000", "208 MB"}},
        work / "o", two_gb);
  // The same from the sensors' latency, the horizon left to its rule.
  check({"validate", base.string(), "--set", "control_period=1e-5", "--set", "duration=1e-4",
         "--set", "sensors.gnss.latency=60", "--set", "sensors.gnss.rate=1"},
        work, "auto horizon",
        {2, {"navigation.horizon", "auto: the largest sensor latency", "at most 1000000"}});
}

// Files are read whole: one beyond the input cap is refused from its size, before reading.
TEST(HostileCaps, InputFilesLargerThanTheCapAreRefusedUnread) {
  const fs::path work = scratch_dir("hostile_file_cap");
  const fs::path big = work / "big.yaml";
  { std::ofstream(big) << kBase; }
  fs::resize_file(big, 200ull << 20);  // sparse: 200 MiB of zeros after the text
  ChildOptions two_gb;
  two_gb.max_memory = 2ull << 30;
  check({"validate", big.string()}, work, "scenario", {2, {big.string(), "MiB", "at most"}}, {},
        two_gb);
  write(work, "m.yaml", mission_yaml("big.csv"));
  { std::ofstream(work / "big.csv") << "x,y\n0,0\n10,0\n"; }
  fs::resize_file(work / "big.csv", 200ull << 20);
  check({"validate", (work / "m.yaml").string()}, work, "mission", {2, {"big.csv", "MiB"}}, {},
        two_gb);
}

// A runs.csv that claims a run far beyond the rows it holds would make --resume list every run
// missing in between: refused with the cap in the message.
TEST(HostileCaps, ResumeOfARunsFileWithAFarIndexIsRefused) {
  const fs::path work = scratch_dir("hostile_holes");
  const fs::path c =
      write(work, "c.yaml", "name: c\nduration: 0.2\ncontroller:\n  type: los-pid\n");
  const fs::path out = work / "camp";
  // A campaign of 10^12 runs of one scenario (no axes: every row is alike), stopped early.
  const Child ch = spawn({"campaign", c.string(), "--runs", "1000000000000", "--out", out.string(),
                          "--quiet", "--threads", "1"},
                         work, "start");
  const auto t0 = Clock::now();
  while (Clock::now() - t0 < std::chrono::seconds(60)) {
    if (fs::exists(out / "runs.csv") && fs::file_size(out / "runs.csv") > 600) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(ch.pid, SIGTERM);
  (void)wait_for(ch, std::chrono::seconds(60));
  std::istringstream in(slurp((out / "runs.csv").string()));
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  ASSERT_EQ(row.rfind("0,", 0), 0u) << row;
  write(out, "runs.csv", header + "\n999999999999" + row.substr(1) + "\n");
  ChildOptions two_gb;
  two_gb.max_memory = 2ull << 30;
  check({"campaign", c.string(), "--runs", "1000000000000", "--out", out.string(), "--resume",
         "--quiet"},
        work, "resume", {2, {"runs.csv", "999999999999", "at most"}}, {}, two_gb);
}

// ================================================================== HostileCancel

// A long single run, a comparison and one case of the field battery stop within a second of
// SIGTERM (exit 143) or SIGINT (exit 130), writing nothing.
TEST(HostileCancel, LongRunsStopWithinASecond) {
  const fs::path work = scratch_dir("hostile_cancel_run");
  const std::vector<std::string> longer = {"--set", "duration=200000", "--set",
                                           "output.record_every=100000"};
  struct Case {
    std::vector<std::string> args;
    int sig;
  };
  auto with = [&](std::vector<std::string> a, const std::string& out) {
    a.insert(a.end(), longer.begin(), longer.end());
    a.insert(a.end(), {"--out", (work / out).string()});
    return a;
  };
  const std::vector<Case> cases = {
      {with({"run", "paper/straight-weak"}, "run-term"), SIGTERM},
      {with({"run", "paper/straight-weak"}, "run-int"), SIGINT},
      {with({"compare", "paper/straight-weak"}, "compare"), SIGTERM},
      {with({"field", "--case", "3"}, "case"), SIGTERM},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string tag = cases[i].args[0] + std::to_string(i);
    SCOPED_TRACE(tag);
    const auto [seconds, x] =
        stop_after(cases[i].args, work, tag, cases[i].sig, std::chrono::milliseconds(1500));
    EXPECT_LT(seconds, 1.0);
    EXPECT_EQ(x.code, 128 + cases[i].sig) << x.err;
    EXPECT_TRUE(has(x.err, "stopped")) << x.err;
    const fs::path out = cases[i].args.back();
    for (const char* f : {"timeseries.csv", "summary.json", "compare.json", "compare.md"})
      EXPECT_FALSE(fs::exists(out / f)) << out / f;
    for (const char* f : {"aftc/timeseries.csv", "aftc/summary.json"})
      EXPECT_FALSE(fs::exists(out / f)) << out / f;
  }
}

// Batteries, campaigns and tuning stop within a second too: while planning the battery's cases,
// while one long run of a campaign or a tuning candidate is under way, and while a tuning SPEC's
// draws are checked.
TEST(HostileCancel, BatteriesCampaignsAndTuningStopWithinASecond) {
  const fs::path work = scratch_dir("hostile_cancel_jobs");
  // A battery of 20,000 cases: planning them takes tens of seconds.
  std::string offsets, headings;
  for (int i = 0; i < 200; ++i) offsets += (i ? ", " : "") + std::to_string(i);
  for (int i = 0; i < 100; ++i) headings += (i ? ", " : "") + std::to_string(3 * i);
  const fs::path battery = write(
      work, "battery.yaml",
      std::string(kBase) +
          "field:\n  vessels: [{preset: paper-usv, speed: 1}]\n  paths: [{name: s, length: 50, "
          "path: {type: straight}}]\n  offsets: [" +
          offsets + "]\n  headings_deg: [" + headings +
          "]\n  disturbances: [{name: none}]\n  motions: [rest]\n  speed_factors: [1]\n");
  const fs::path long_scenario = write(work, "long.yaml",
                                       "name: long\nduration: 200000\ncontroller:\n  type: "
                                       "los-pid\noutput:\n  record_every: 100000\ncampaign:\n  "
                                       "runs: 2\n");
  const fs::path long_spec = write(work, "long-spec.yaml",
                                   "scenarios:\n  - {scenario: long.yaml, controller: aftc}\n"
                                   "parameters:\n  - {key: controller.aftc.k_psi, min: 1, max: "
                                   "20}\n  - {key: controller.aftc.k_r, min: 1, max: 20}\n"
                                   "objective: {terms: {iea_ye: 1}}\nbudget: 4\n");
  const fs::path draws_spec = write(
      work, "draws-spec.yaml",
      "scenarios:\n  - {scenario: paper/straight-weak, draws: 100000, held_out: 100000, vary: "
      "{initial_state.y: {uniform: [0, 5]}}}\nparameters:\n  - {key: controller.aftc.k_psi, min: "
      "1, max: 20}\n  - {key: controller.aftc.k_r, min: 1, max: 20}\n"
      "objective: {terms: {iea_ye: 1}}\nbudget: 4\n");
  struct Case {
    std::string tag;
    std::vector<std::string> args;
  };
  const std::vector<Case> cases = {
      {"field planning", {"field", battery.string(), "--out", (work / "f").string(), "--quiet"}},
      {"campaign", {"campaign", long_scenario.string(), "--out", (work / "c").string(), "--quiet"}},
      {"tune",
       {"tune", long_spec.string(), "--out", (work / "t").string(), "--quiet", "--no-figures"}},
      {"tune draws", {"tune", draws_spec.string(), "--out", (work / "d").string(), "--quiet"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.tag);
    const auto [seconds, x] =
        stop_after(c.args, work, c.tag, SIGTERM, std::chrono::milliseconds(2000));
    EXPECT_LT(seconds, 1.0);
    EXPECT_EQ(x.code, 143) << x.err;
    expect_own_words(x.err);
  }
  // The campaign's stopped run left no row: its runs.csv holds the header alone.
  std::istringstream rows(slurp((work / "c" / "runs.csv").string()));
  std::string line;
  int n = 0;
  while (std::getline(rows, line)) ++n;
  EXPECT_EQ(n, 1);
}

// Planning a battery case at an absurd speed ends at once (the path's curvature is scanned over
// one period of the path, not over the distance sailed at that speed).
TEST(HostileCancel, AbsurdSpeedInTheBatteryIsPlannedAtOnce) {
  const fs::path work = scratch_dir("hostile_speed");
  const fs::path battery = one_case_battery(work, "{preset: paper-usv, speed: 1e300}",
                                            "{type: sine, amplitude: 2, wavelength: 20}");
  const auto t0 = Clock::now();
  const Exit x = run({"field", battery.string(), "--out", (work / "f").string(), "--quiet"}, work,
                     "speed", {}, std::chrono::seconds(60));
  EXPECT_FALSE(x.timed_out);
  EXPECT_LT(Clock::now() - t0, std::chrono::seconds(20));
  expect_own_words(x.err);
}

// ================================================================== HostileNormalisation

TEST(HostileNormalisation, NothingIsSilentlyTurnedIntoSomethingElse) {
  const fs::path work = scratch_dir("hostile_normal");
  const fs::path base = write(work, "base.yaml", kBase);
  check({"field", "--case", "-1", "--out", (work / "f").string()}, work, "case -1",
        {2, {"--case", "found '-1'"}}, work / "f");
  const fs::path camp = write(work, "c.yaml", std::string(kBase) + "campaign:\n  runs: 1\n");
  check({"campaign", camp.string(), "--seed", "-1", "--out", (work / "c").string()}, work,
        "seed -1", {2, {"--seed", "found '-1'"}}, work / "c");
  check({"campaign", camp.string(), "--replay", "-1"}, work, "replay -1", {2, {"--replay"}});
  for (const std::vector<std::string>& cmd : {std::vector<std::string>{"run", base.string()},
                                              {"compare", base.string()},
                                              {"campaign", camp.string()},
                                              {"field"},
                                              {"tune", base.string()},
                                              {"reproduce"}}) {
    std::vector<std::string> args = cmd;
    args.insert(args.end(), {"--out", ""});
    check(args, work, cmd[0] + " --out ''", {2, {"--out", "empty"}});
  }
  check({"validate", base.string(), "--set", "duration.=3"}, work, "trailing dot",
        {2, {"duration.", "empty component"}});
  const fs::path two = write(work, "two.yaml", std::string(kBase) + "---\nduration: -5\n");
  check({"validate", two.string()}, work, "second document",
        {2, {two.string() + ":9:", "second YAML document"}});
  // A duration that is no multiple of the control period: a warning naming both numbers and the
  // duration the run covers.
  const Exit w =
      check({"validate", base.string(), "--set", "duration=5.004"}, work, "duration",
            {0, {"duration 5.004 s", "control_period 0.01 s", "500 periods", "t = 5 s"}});
  EXPECT_TRUE(has(w.err, "warning:")) << w.err;
}

// The second-document check asks the parser for two documents, no more: on this text (found by
// fuzz_scenario) asking until there are none never ends.
TEST(HostileNormalisation, TheDocumentCheckEnds) {
  const fs::path work = scratch_dir("hostile_two_documents");
  const std::string text = slurp(std::string(COXSWAIN_SOURCE_DIR) +
                                 "/fuzz/regressions/fuzz_scenario/loadall-never-ends.yaml");
  ASSERT_EQ(text.size(), 64u);
  const fs::path p = write(work, "f.yaml", text);
  const auto t0 = Clock::now();
  const Exit x = run({"validate", p.string()}, work, "loop", {}, std::chrono::seconds(20));
  EXPECT_FALSE(x.timed_out);
  EXPECT_LT(Clock::now() - t0, std::chrono::seconds(10));
  EXPECT_EQ(x.code, 2) << x.err;
  expect_own_words(x.err);
}

// ================================================================== HostileDomains

// A continuous distribution over an integer key: every draw but a few is refused. Caught when
// planning, from the key's kind, however the probe values fall; nothing is written.
TEST(HostileDomains, ContinuousDrawsOfAnIntegerKeyAreRefusedBeforeAnyOutput) {
  const fs::path work = scratch_dir("hostile_domains");
  for (const char* dist : {"{uniform: [1, 3]}", "{normal: [2, 1]}"}) {
    const fs::path c = write(work, "c.yaml",
                             std::string(kBase) +
                                 "campaign:\n  runs: 4\n  vary:\n    "
                                 "integrator.substeps: " +
                                 dist + "\n");
    check({"campaign", c.string(), "--out", (work / "o").string(), "--quiet"}, work, dist,
          {2, {"campaign.vary.integrator.substeps", "integer", "choice"}}, work / "o");
  }
}

// ================================================================== HostileMessages

TEST(HostileMessages, LongValuesAreCutInMessages) {
  const fs::path work = scratch_dir("hostile_long");
  const fs::path big =
      write(work, "big.yaml", "name: big\nduration: " + std::string(100000, 'x') + "\n");
  const Exit x = check({"validate", big.string()}, work, "long", {2, {"duration", "..."}});
  EXPECT_LT(x.err.size(), 1000u) << x.err.size();
}

// A UTF-8 byte-order mark starts a CSV as it may start a .plan: accepted.
TEST(HostileMessages, CsvByteOrderMarkIsAccepted) {
  const fs::path work = scratch_dir("hostile_bom");
  write(work, "w.csv", "\xef\xbb\xbfx,y\n0,0\n10,0\n");
  const fs::path s = write(work, "s.yaml", mission_yaml("w.csv"));
  check({"validate", s.string()}, work, "bom", {0, {}});
}

// A NUL byte in a file, or a NUL character in a value (YAML's "\0"), is reported where it is, not
// cut at.
// A key inside a map given by --set is located in the --set, not at the --set text's line and
// column as if they were the file's.
TEST(HostileMessages, KeysOfASetMapAreSaidToComeFromIt) {
  const fs::path work = scratch_dir("hostile_set_map");
  const fs::path base = write(work, "base.yaml", kBase);
  const Exit x = check({"validate", base.string(), "--set", "path={type: circle, radius: -1}"},
                       work, "path", {2, {"path.radius", "> 0", "(from --set path)"}});
  EXPECT_FALSE(has(x.err, base.string() + ":1:")) << x.err;
}

TEST(HostileMessages, NulIsReportedWhereItIs) {
  const fs::path work = scratch_dir("hostile_nul");
  const fs::path raw = write(work, "raw.yaml", std::string("name: a\nduration: 5\0junk\n", 25));
  check({"validate", raw.string()}, work, "raw", {2, {raw.string() + ":2:12:", "NUL"}});
  const fs::path esc = write(work, "esc.yaml", std::string(kBase) + "description: \"ab\\0cd\"\n");
  check({"validate", esc.string()}, work, "escaped", {2, {"description", "NUL"}});
  write(work, "w.csv", std::string("x,y\n0,0\n10,\0\n", 13));
  const fs::path m = write(work, "m.yaml", mission_yaml("w.csv"));
  check({"validate", m.string()}, work, "csv", {2, {"w.csv:3:", "NUL"}});
}

// Only the real problem is reported: no error that follows from an earlier one, and the cap of a
// value is in its message.
TEST(HostileMessages, NoFollowOnErrorsAndCapsAreStated) {
  const fs::path work = scratch_dir("hostile_follow_on");
  const fs::path spec = write(
      work, "spec.yaml",
      "scenarios:\n  - {scenario: paper/straight-weak}\nparameters:\n"
      "  - {key: controller.aftc.k_psi, min: 1, max: 20}\n"
      "  - {key: controller.aftc.k_nope, min: 1, max: 20}\nobjective: {terms: {iea_ye: 1}}\n");
  const Exit x = check({"tune", spec.string(), "--out", (work / "t").string()}, work, "bobyqa",
                       {2, {"parameters.1.key", "k_nope"}}, work / "t");
  EXPECT_FALSE(has(x.err, "bobyqa")) << x.err;
  const fs::path budget = write(work, "budget.yaml",
                                "scenarios:\n  - {scenario: paper/straight-weak}\nparameters:\n"
                                "  - {key: controller.aftc.k_psi, min: 1, max: 20}\n"
                                "  - {key: controller.aftc.k_r, min: 1, max: 20}\n"
                                "objective: {terms: {iea_ye: 1}}\nbudget: 2000000000\n");
  check({"tune", budget.string(), "--out", (work / "b").string()}, work, "budget",
        {2, {"budget", "1000000000"}}, work / "b");
  check({"tune", budget.string(), "--budget", "5000000000", "--out", (work / "c").string()}, work,
        "--budget", {2, {"--budget", "1000000000"}}, work / "c");
  // A byte-order mark that is not accepted would be one problem, reported once.
  write(work, "w.csv", "\xef\xbb\xbfq,y\n0,0\n10,0\n");
  const fs::path m = write(work, "m.yaml", mission_yaml("w.csv"));
  const Exit b = check({"validate", m.string()}, work, "csv", {2, {"unknown column 'q'"}});
  EXPECT_FALSE(has(b.err, "the header must name")) << b.err;
}

// A controller context that is not valid is reported as what it is, not as a derived gain.
TEST(HostileMessages, ContextProblemsAreNamedAsSuch) {
  ControllerContext ctx;
  ctx.nominal.m11 = -1.0;
  try {
    AftcController c(ctx, AftcParams{});
    FAIL() << "accepted a negative nominal m11";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(has(e.what(), "nominal.m11")) << e.what();
  }
  ControllerContext h;
  h.control_period = -0.01;
  EXPECT_THROW(AftcController(h, AftcParams{}), std::invalid_argument);
  ControllerContext lim;
  lim.limits.tau_u_min = 10.0;
  lim.limits.tau_u_max = -10.0;
  try {
    AftcController c(lim, AftcParams{});
    FAIL() << "accepted inverted limits";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(has(e.what(), "limits.tau_u_min")) << e.what();
  }
}

// Forward Euler's stability of the tracking differentiators is decided without cancellation: at
// h = 1e-7 s, iota1 h = 2e-6 is far inside the limit (iota h < 2 for the repeated pole).
TEST(HostileMessages, TinyControlPeriodIsNotCalledUnstable) {
  const Td3Params td3;
  const Td2Params td2;
  for (const double h : {1e-4, 1e-6, 1e-7, 1e-9, 1e-12}) {
    EXPECT_TRUE(TrackingDifferentiator3::euler_stable(td3, h)) << h;
    EXPECT_TRUE(TrackingDifferentiator2::euler_stable(td2, h)) << h;
  }
  EXPECT_FALSE(TrackingDifferentiator3::euler_stable(td3, 2.5 / td3.iota));
  EXPECT_FALSE(TrackingDifferentiator2::euler_stable(td2, 2.5 / td2.iota));
  const fs::path work = scratch_dir("hostile_tiny_h");
  check(
      {"validate", "paper/straight-weak", "--set", "control_period=1e-7", "--set", "duration=1e-3"},
      work, "h", {0, {}});
}

// ================================================================== HostileOutputs

// Every refusal comes before the output folder is made: gains a controller refuses, a record
// beyond its cap, and the same for compare and one case of the battery.
TEST(HostileOutputs, NoFolderBeforeTheInputIsKnownToBeGood) {
  const fs::path work = scratch_dir("hostile_folders");
  const std::vector<std::string> bad_gain = {"--set", "controller.aftc.iota1=1000"};
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  const fs::path o = work / "o";
  check(with({"run", "paper/straight-weak", "--out", o.string()}, bad_gain), work, "run",
        {2, {"iota1"}}, o);
  check({"run", "paper/straight-weak", "--set", "duration=1e7", "--out", o.string()}, work,
        "record", {2, {"output.record_every"}}, o);
  check(with({"compare", "paper/straight-weak", "--out", o.string()}, bad_gain), work, "compare",
        {2, {"iota1"}}, o);
  check(with({"field", "--case", "3", "--out", o.string()}, bad_gain), work, "case", {2, {"iota1"}},
        o);
}

// ================================================================== HostileReaders

// A battery's path section without a type is the scenario's default, a straight line (found by
// fuzz_field: the reader asked an absent key for its kind, and yaml-cpp threw).
TEST(HostileReaders, BatteryPathWithoutTypeIsAStraightLine) {
  const fs::path work = scratch_dir("hostile_battery_path");
  const fs::path battery =
      one_case_battery(work, "{preset: paper-usv, speed: 1}", "{heading_deg: 30}");
  const Exit x = check({"field", battery.string(), "--out", (work / "f").string(), "--quiet",
                        "--controllers", "los-pid"},
                       work, "no type", {0, {}});
  EXPECT_TRUE(has(x.out, "los-pid    succeeded 1/1")) << x.out;
}

// An ArduPilot / Mission Planner .waypoints file meets the rules of the other mission readers: a
// NUL byte located, a byte-order mark accepted, a long cell cut in the message, a waypoint the
// flat-earth frame would misplace refused.
TEST(HostileReaders, WaypointsFileMeetsTheMissionReadersRules) {
  const fs::path work = scratch_dir("hostile_waypoints");
  const std::string home = "0\t1\t0\t16\t0\t0\t0\t0\t63.44\t10.39\t0\t1\n";
  const auto item = [](const std::string& lat, const std::string& lon) {
    return "1\t0\t3\t16\t0\t5\t0\t0\t" + lat + "\t" + lon + "\t0\t1\n";
  };
  const fs::path s = write(work, "s.yaml", mission_yaml("w.waypoints"));
  write(work, "w.waypoints", "\xef\xbb\xbfQGC WPL 110\n" + home + item("63.441", "10.39"));
  check({"validate", s.string()}, work, "bom", {0, {}});
  write(work, "w.waypoints", std::string("QGC WPL 110\n0\t1\t0\t1\0", 20));
  check({"validate", s.string()}, work, "nul", {2, {"w.waypoints:2:8:", "NUL"}});
  write(work, "w.waypoints", "QGC WPL 110\n" + home + item(std::string(100000, '7'), "10.39"));
  const Exit x = check({"validate", s.string()}, work, "long", {2, {"PARAM5/LAT", "..."}});
  EXPECT_LT(x.err.size(), 1000u) << x.err.size();
  write(work, "w.waypoints", "QGC WPL 110\n" + home + item("63.44", "10.9"));
  check({"validate", s.string()}, work, "far", {2, {"w.waypoints:3:", "flat-earth", "misplaces"}});
}

// ================================================================== HostileGeodesy

// The flat-earth frame holds near its origin: a waypoint it would misplace by more than its
// acceptance radius (far from the origin, or near a pole) is refused, with the error and the
// distance.
TEST(HostileGeodesy, WaypointsBeyondTheFlatEarthFramesValidityAreRefused) {
  const fs::path work = scratch_dir("hostile_geodesy");
  write(work, "far.csv", "lat,lon\n0,0\n0,0.01\n0,160\n");
  check({"validate", write(work, "far.yaml", mission_yaml("far.csv")).string()}, work, "far",
        {2, {"far.csv:4:", "flat-earth", "km from the origin"}});
  write(work, "pole.csv", "lat,lon\n89.99,0\n89.99,90\n");
  check({"validate", write(work, "pole.yaml", mission_yaml("pole.csv")).string()}, work, "pole",
        {2, {"pole.csv:3:", "flat-earth"}});
  write(work, "far.plan", plan_text("", "0, 0", "0, 150"));
  check({"validate", write(work, "plan.yaml", mission_yaml("far.plan")).string()}, work, "plan",
        {2, {"/mission/items/1", "flat-earth"}});
  // A harbour mission is well inside: 63.44 deg N, a few hundred metres.
  check({"validate", "missions/harbour"}, work, "harbour", {0, {}});
}

// A track exported through output.origin is mapped by the same frame: where it misplaces the
// track by more than a metre (200 m east of an origin at 89.99 deg N: about 18 m), the run warns
// with the figure; at 63 deg N it does not.
TEST(HostileGeodesy, ExportedTrackFarFromTheFramesValidityWarns) {
  const fs::path work = scratch_dir("hostile_export_pole");
  const fs::path base = write(work, "base.yaml", kBase);
  const std::vector<std::string> pole = {
      "run",   base.string(),         "--set", "duration=200",
      "--set", "path.heading_deg=90", "--set", "output.origin={lat: 89.99, lon: 0}",
      "--set", "output.export=[gpx]", "--out", (work / "pole").string()};
  const Exit x =
      check(pole, work, "pole", {0, {"flat-earth frame", "misplaces the exported track"}});
  EXPECT_TRUE(has(slurp((work / "pole" / "summary.json").string()), "flat_earth"));
  std::vector<std::string> south = pole;
  south[7] = "output.origin={lat: 63, lon: 10}";
  south.back() = (work / "south").string();
  const Exit y = check(south, work, "south", {0, {}});
  EXPECT_FALSE(has(y.err, "flat-earth")) << y.err;
}

// The error the refusal is decided by, against its leading term east of the origin:
// d^2 tan|mu0| / (2 R_N) (a parallel curving towards the pole under the tangent plane).
TEST(HostileGeodesy, MapErrorFollowsTheTangentPlanesLeadingTerm) {
  const FlatEarth f60({60.0, 5.0});
  const GeoPoint east{60.0, 5.18};
  const double d = f60.distance(east);
  const double leading =
      d * d * std::tan(60.0 * M_PI / 180.0) / (2.0 * f60.prime_vertical_radius());
  EXPECT_NEAR(d, 10040.0, 10.0);
  EXPECT_NEAR(f60.map_error(east), leading, 0.02 * leading);      // 13.7 m
  EXPECT_LT(f60.map_error({60.09, 5.0}), 0.1);                    // 10 km north: 6.5 cm
  EXPECT_LT(FlatEarth({0.0, 0.0}).map_error({0.0, 0.09}), 0.01);  // the equator: 4 mm
  EXPECT_LT(f60.map_error({60.0, 5.0}), 1e-6);
}
