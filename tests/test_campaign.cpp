// Campaigns: sampling (ranges, moments, portability), the grid, thread-count independence,
// interruption and resume, refusal of bad input and of a mismatched resume, and (in builds with
// MPI) the equality of the sharded and the threaded run.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_helpers.hpp"
#include "coxswain/experiment/campaign.hpp"
#include "coxswain/experiment/run.hpp"

extern char** environ;

using namespace coxswain;
using namespace coxswain::test;
namespace fs = std::filesystem;

namespace {

/// The shipped straight-weak scenario with a campaign section appended.
std::string scenario_with(const std::string& campaign) {
  return std::string(shipped_scenario_text("paper/straight-weak")) + "\ncampaign:\n" + campaign;
}

fs::path write_scenario(const fs::path& dir, const std::string& campaign,
                        const std::string& name = "c.yaml") {
  const fs::path p = dir / name;
  write_text(p, scenario_with(campaign));
  return p;
}

const char* kMixed =
    "  runs: 12\n"
    "  seed: 42\n"
    "  vary:\n"
    "    initial_state.y: {uniform: [-10, 10]}\n"
    "    vessel.deviation.k_u: {normal: [0.1, 0.05]}\n"
    "    controller.type: {choice: [aftc, los-pid]}\n";

CampaignOptions options(const fs::path& scenario, const fs::path& out) {
  CampaignOptions o;
  o.scenario = scenario.string();
  o.overrides = {"duration=5"};
  o.out_dir = out.string();
  o.threads = 2;
  return o;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

double to_double(const std::string& s) {
  double v = std::nan("");
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (const char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  f.push_back(cur);
  return f;
}

double ulp_distance(double a, double b) {
  if (a == b) return 0;
  return std::fabs(a - b) / (std::nextafter(std::fabs(b), INFINITY) - std::fabs(b));
}

}  // namespace

// ---------------------------------------------------------------- sampling

TEST(CampaignSampling, PortableLogWithinOneUlpOfStdLog) {
  EXPECT_EQ(portable_log(1.0), 0.0);
  EXPECT_TRUE(std::isinf(portable_log(0.0)));
  EXPECT_TRUE(std::isnan(portable_log(-1.0)));
  double worst = 0;
  for (int i = 1; i <= 200000; ++i) {
    // Log-spaced over (1e-300, 1e300), plus the region near 1 where cancellation is worst.
    const double x = std::pow(10.0, -300.0 + 600.0 * i / 200000.0);
    worst = std::max(worst, ulp_distance(portable_log(x), std::log(x)));
    const double y = 1.0 + (i - 100000) * 1e-6;
    if (y != 1.0) worst = std::max(worst, ulp_distance(portable_log(y), std::log(y)));
  }
  EXPECT_LE(worst, 1.0);
}

TEST(CampaignSampling, PortableLogOfSubnormalsAndPowersOfTwoIsWithinOneUlp) {
  // The subnormals take frexp's way, the normal doubles their bits'; powers of two are exact.
  double worst = 0;
  for (double x : {4.9406564584124654e-324, 1e-320, 2.2250738585072009e-308, 1e-310})
    worst = std::max(worst, ulp_distance(portable_log(x), std::log(x)));
  EXPECT_LE(worst, 1.0);
  for (int e = -1074; e <= 1023; ++e) {
    const double x = std::ldexp(1.0, e);
    ASSERT_LE(ulp_distance(portable_log(x), std::log(x)), 1.0) << "2^" << e;
  }
  const double big = std::numeric_limits<double>::max();
  EXPECT_LE(ulp_distance(portable_log(big), std::log(big)), 1.0);
}

TEST(CampaignSampling, GoldenSamplesAreTheSameEverywhere) {
  // These exact values are what every platform must produce (xoshiro256**, SplitMix64 keys,
  // portable normal sampling). A change here changes every campaign's samples: bump the format.
  const fs::path dir = scratch_dir("campaign_golden");
  CampaignOptions o = options(write_scenario(dir, kMixed), dir / "out");
  const CampaignPlan plan = plan_campaign(o);
  const std::vector<std::vector<std::string>> expected = {
      {"7.4230591343107655", "0.10640521036106543", "aftc"},
      {"-3.717442864778107", "0.05162693467115356", "aftc"},
      {"-3.320367568695639", "0.11780273814329348", "los-pid"},
      {"7.321255142058956", "0.17198507164181198", "los-pid"}};
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_EQ(campaign_run_values(plan, i).values, expected[i]) << "run " << i;
}

TEST(CampaignSampling, ValuesLieInTheirRangesWithTheRightMoments) {
  const fs::path dir = scratch_dir("campaign_moments");
  CampaignOptions o =
      options(write_scenario(dir,
                             "  vary:\n"
                             "    initial_state.y: {uniform: [-3, 7]}\n"
                             "    initial_state.x: {normal: [2, 0.5]}\n"
                             "    controller.type: {choice: [aftc, annc, los-pid]}\n"),
              dir / "out");
  o.runs = 200000;
  const CampaignPlan plan = plan_campaign(o);
  const double n = 200000;
  double su = 0, suu = 0, sn = 0, snn = 0;
  std::map<std::string, int> counts;
  for (std::uint64_t i = 0; i < 200000; ++i) {
    const auto v = campaign_run_values(plan, i).values;
    const double u = to_double(v[0]), z = to_double(v[1]);
    ASSERT_GE(u, -3.0);
    ASSERT_LE(u, 7.0);
    ASSERT_TRUE(std::isfinite(z));
    ASSERT_TRUE(v[2] == "aftc" || v[2] == "annc" || v[2] == "los-pid") << v[2];
    su += u, suu += u * u, sn += z, snn += z * z;
    ++counts[v[2]];
  }
  // Tolerance: 5 standard errors of each estimator (a false alarm has probability ~6e-7).
  const double mean_u = su / n, var_u = suu / n - mean_u * mean_u;
  const double w = 10.0, th_var_u = w * w / 12.0;
  EXPECT_NEAR(mean_u, 2.0, 5 * std::sqrt(th_var_u / n));
  // Var of the sample variance: (mu4 - sigma^4) / n, with mu4 = w^4 / 80 for a uniform.
  EXPECT_NEAR(var_u, th_var_u, 5 * std::sqrt((std::pow(w, 4) / 80 - th_var_u * th_var_u) / n));
  const double mean_n = sn / n, var_n = snn / n - mean_n * mean_n;
  EXPECT_NEAR(mean_n, 2.0, 5 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(var_n, 0.25, 5 * std::sqrt(2 * std::pow(0.25, 2) / n));  // mu4 = 3 sigma^4
  for (const auto& [name, c] : counts)
    EXPECT_NEAR(c / n, 1.0 / 3.0, 5 * std::sqrt((1.0 / 3) * (2.0 / 3) / n)) << name;
}

TEST(CampaignSampling, ValuesDependOnSeedReplicateAndKeyOnly) {
  const fs::path dir = scratch_dir("campaign_streams");
  CampaignOptions one =
      options(write_scenario(dir, "  vary:\n    initial_state.y: {uniform: [0, 1]}\n", "a.yaml"),
              dir / "o");
  CampaignOptions two = options(write_scenario(dir,
                                               "  vary:\n"
                                               "    vessel.deviation.k_r: {uniform: [0, 0.2]}\n"
                                               "    initial_state.y: {uniform: [0, 1]}\n"
                                               "  grid:\n"
                                               "    controller.u_d: [0.8, 1.2]\n",
                                               "b.yaml"),
                                dir / "o");
  one.runs = two.runs = 10;
  const CampaignPlan p1 = plan_campaign(one), p2 = plan_campaign(two);
  ASSERT_EQ(p2.total_runs, 20u);
  for (std::uint64_t i = 0; i < 10; ++i) {
    const std::string y = campaign_run_values(p1, i).values[0];
    // Another axis beside it does not change it; both grid points see the same draws.
    EXPECT_EQ(campaign_run_values(p2, i).values[2], y);
    EXPECT_EQ(campaign_run_values(p2, 10 + i).values[2], y);
  }
  one.seed = 2;
  EXPECT_NE(campaign_run_values(plan_campaign(one), 0).values[0],
            campaign_run_values(p1, 0).values[0]);
}

// ---------------------------------------------------------------- grid and runs

TEST(CampaignGrid, FullFactorialInRowMajorOrder) {
  const fs::path dir = scratch_dir("campaign_grid");
  CampaignOptions o = options(write_scenario(dir,
                                             "  runs: 2\n"
                                             "  grid:\n"
                                             "    controller.type: [aftc, annc, los-pid]\n"
                                             "    initial_state.y: [-5, 5]\n"),
                              dir / "out");
  const CampaignResult r = run_campaign(o);
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.plan.grid_points, 6u);
  const auto lines = lines_of(slurp((dir / "out" / "runs.csv").string()));
  ASSERT_EQ(lines.size(), 13u);
  EXPECT_EQ(lines[0].rfind("run,controller.type,initial_state.y,status,iea_xe,", 0), 0u)
      << lines[0];
  std::multiset<std::pair<std::string, std::string>> seen;
  std::vector<std::pair<std::string, std::string>> order;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = fields_of(lines[i]);
    EXPECT_EQ(f[0], std::to_string(i - 1));
    seen.insert({f[1], f[2]});
    order.emplace_back(f[1], f[2]);
  }
  for (const char* t : {"aftc", "annc", "los-pid"})
    for (const char* y : {"-5", "5"}) EXPECT_EQ(seen.count({t, y}), 2u) << t << " " << y;
  // Runs of a point are adjacent; the last key varies fastest.
  EXPECT_EQ(order[0], order[1]);
  EXPECT_EQ(order[2], (std::pair<std::string, std::string>{"aftc", "5"}));
  EXPECT_EQ(order[4], (std::pair<std::string, std::string>{"annc", "-5"}));
}

TEST(CampaignRun, SameRowsWithOneAndTwoThreads) {
  const fs::path dir = scratch_dir("campaign_threads");
  const fs::path sc = write_scenario(dir, kMixed);
  CampaignOptions a = options(sc, dir / "t1"), b = options(sc, dir / "t2");
  a.threads = 1;
  b.threads = 2;
  run_campaign(a);
  run_campaign(b);
  const std::string ra = slurp((dir / "t1" / "runs.csv").string());
  EXPECT_EQ(lines_of(ra).size(), 13u);
  EXPECT_EQ(ra, slurp((dir / "t2" / "runs.csv").string()));
  EXPECT_EQ(slurp((dir / "t1" / "campaign.json").string()),
            slurp((dir / "t2" / "campaign.json").string()));
  // Without an output directory: the same summary, in memory.
  CampaignOptions m = options(sc, "");
  m.out_dir.clear();
  EXPECT_EQ(run_campaign(m).json, slurp((dir / "t1" / "campaign.json").string()));
}

TEST(CampaignRun, RowMetricsEqualThoseOfRunScenario) {
  const fs::path dir = scratch_dir("campaign_same_as_run");
  CampaignOptions o = options(write_scenario(dir, kMixed), dir / "out");
  const CampaignPlan plan = plan_campaign(o);
  for (std::uint64_t i : {0u, 5u, 11u}) {
    const auto v = campaign_run_values(plan, i);
    const RunArtifacts run = run_scenario(load_scenario(o.scenario, v.overrides));
    const auto f = fields_of(campaign_row(plan, i));
    std::size_t col = 1 + v.values.size();
    EXPECT_EQ(f[col], run_status_name(run.result.status));
    for (const auto& [name, value] : metric_list(run.result.metrics)) {
      ++col;
      if (std::isnan(value))
        EXPECT_EQ(f[col], "") << name;
      else
        EXPECT_EQ(to_double(f[col]), value) << name;  // bit for bit
    }
  }
}

TEST(CampaignRun, InvalidSampledRunsAreRecordedNotFatal) {
  // A normal mass around 1 kg with sd 2 kg: the probes (mean, mean + sd/2) pass, some draws are
  // negative and are rejected by the loader, run by run.
  const fs::path dir = scratch_dir("campaign_invalid");
  const fs::path sc =
      write_scenario(dir, "  runs: 10\n  vary:\n    vessel.m11: {normal: [1, 2]}\n");
  CampaignOptions o = options(sc, dir / "out");
  const CampaignResult r = run_campaign(o);
  EXPECT_TRUE(r.complete);
  EXPECT_GT(r.counts.invalid, 0u);
  EXPECT_EQ(r.counts.invalid + r.counts.ok + r.counts.diverged, 10u);
  ASSERT_FALSE(r.messages.empty());
  EXPECT_NE(r.messages[0].find("vessel.m11"), std::string::npos) << r.messages[0];
  const auto j = nlohmann::json::parse(slurp((dir / "out" / "campaign.json").string()));
  EXPECT_EQ(j["invalid"], r.counts.invalid);
  const CliResult cli =
      run_cli("campaign '" + sc.string() + "' --set duration=5 --quiet --force --out '" +
                  (dir / "out").string() + "'",
              dir);
  EXPECT_EQ(cli.code, 2) << cli.err;
}

TEST(CampaignStats, SummaryAgreesWithTheRows) {
  const fs::path dir = scratch_dir("campaign_stats");
  CampaignOptions o = options(write_scenario(dir, kMixed), dir / "out");
  o.runs = 40;
  run_campaign(o);
  const auto lines = lines_of(slurp((dir / "out" / "runs.csv").string()));
  const auto header = fields_of(lines[0]);
  const auto col = std::find(header.begin(), header.end(), "iea_ye") - header.begin();
  const auto st = std::find(header.begin(), header.end(), "status") - header.begin();
  std::vector<double> v;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = fields_of(lines[i]);
    if (f[st] == "ok") v.push_back(to_double(f[col]));
  }
  const auto j = nlohmann::json::parse(slurp((dir / "out" / "campaign.json").string()));
  EXPECT_EQ(j["runs"], 40);
  EXPECT_EQ(j["ok"], v.size());
  const auto& m = j["metrics"]["iea_ye"];
  double sum = 0;
  for (double x : v) sum += x;
  std::sort(v.begin(), v.end());
  EXPECT_DOUBLE_EQ(m["mean"].get<double>(), sum / v.size());
  EXPECT_EQ(m["min"].get<double>(), v.front());
  EXPECT_EQ(m["max"].get<double>(), v.back());
  EXPECT_DOUBLE_EQ(m["p50"].get<double>(),
                   (v[19] + v[20]) / 2);  // 40 values: between 20th and 21st
  EXPECT_GE(m["p95"].get<double>(), v[36]);
  EXPECT_LE(m["p95"].get<double>(), v[38]);
}

// ---------------------------------------------------------------- interruption and resume

TEST(CampaignResume, StoppedThenResumedEqualsUninterrupted) {
  const fs::path dir = scratch_dir("campaign_resume");
  const fs::path sc = write_scenario(dir, kMixed);
  CampaignOptions full = options(sc, dir / "full");
  run_campaign(full);
  CampaignOptions part = options(sc, dir / "part");
  part.stop_after = 7;
  const CampaignResult r1 = run_campaign(part);
  EXPECT_FALSE(r1.complete);
  EXPECT_EQ(r1.counts.done, 7u);
  EXPECT_EQ(lines_of(slurp((dir / "part" / "runs.csv").string())).size(), 8u);
  const auto partial = nlohmann::json::parse(slurp((dir / "part" / "campaign.json").string()));
  EXPECT_EQ(partial["complete"], false);
  part.stop_after = 0;
  part.resume = true;
  part.threads = 1;
  const CampaignResult r2 = run_campaign(part);
  EXPECT_TRUE(r2.complete);
  EXPECT_EQ(r2.resumed, 7u);
  EXPECT_EQ(slurp((dir / "part" / "runs.csv").string()),
            slurp((dir / "full" / "runs.csv").string()));
  EXPECT_EQ(slurp((dir / "part" / "campaign.json").string()),
            slurp((dir / "full" / "campaign.json").string()));
  // Resuming a complete campaign changes nothing.
  EXPECT_EQ(run_campaign(part).counts.done_now, 0u);
  EXPECT_EQ(slurp((dir / "part" / "runs.csv").string()),
            slurp((dir / "full" / "runs.csv").string()));
}

TEST(CampaignResume, FillsHolesAndDropsALineCutShort) {
  const fs::path dir = scratch_dir("campaign_holes");
  const fs::path sc = write_scenario(dir, kMixed);
  run_campaign(options(sc, dir / "full"));
  const std::string full = slurp((dir / "full" / "runs.csv").string());
  auto lines = lines_of(full);
  // Keep the header and runs 0, 2, 3, 6, 7, then half of run 8's line (a kill mid-write).
  std::string damaged = lines[0] + "\n";
  for (int i : {1, 3, 4, 7, 8}) damaged += lines[i] + "\n";
  damaged += lines[9].substr(0, lines[9].size() / 2);
  fs::create_directories(dir / "part");
  fs::copy_file(dir / "full" / "campaign.lock.json", dir / "part" / "campaign.lock.json");
  write_text(dir / "part" / "runs.csv", damaged);
  CampaignOptions o = options(sc, dir / "part");
  o.resume = true;
  const CampaignResult r = run_campaign(o);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.resumed, 5u);
  EXPECT_EQ(r.counts.done_now, 7u);
  EXPECT_EQ(slurp((dir / "part" / "runs.csv").string()), full);
  EXPECT_EQ(slurp((dir / "part" / "campaign.json").string()),
            slurp((dir / "full" / "campaign.json").string()));
}

TEST(CampaignResume, RefusesAnotherCampaign) {
  const fs::path dir = scratch_dir("campaign_mismatch");
  const fs::path sc = write_scenario(dir, kMixed);
  CampaignOptions o = options(sc, dir / "out");
  o.stop_after = 3;
  run_campaign(o);
  const std::string before = slurp((dir / "out" / "runs.csv").string());
  auto refused = [&](CampaignOptions x, const std::string& fragment) {
    x.resume = true;
    x.stop_after = 0;
    try {
      run_campaign(x);
      ADD_FAILURE() << "resume accepted; expected a refusal mentioning " << fragment;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
    EXPECT_EQ(slurp((dir / "out" / "runs.csv").string()), before);
  };
  CampaignOptions seed = o;
  seed.seed = 43;
  refused(seed, "seed");
  CampaignOptions runs = o;
  runs.runs = 13;
  refused(runs, "runs");
  CampaignOptions set = o;
  set.overrides = {"duration=6"};
  refused(set, "overrides");
  write_scenario(dir, std::string(kMixed) + "    initial_state.x: {uniform: [0, 1]}\n", "c2.yaml");
  CampaignOptions spec = o;
  spec.scenario = (dir / "c2.yaml").string();
  refused(spec, "scenario_hash");
  CampaignOptions none = options(sc, dir / "empty");
  refused(none, "no campaign to resume");
  // And from the command line: exit code 2.
  const CliResult cli =
      run_cli("campaign '" + sc.string() + "' --set duration=5 --seed 9 --resume --quiet --out '" +
                  (dir / "out").string() + "'",
              dir);
  EXPECT_EQ(cli.code, 2);
  EXPECT_NE(cli.err.find("not the same campaign"), std::string::npos) << cli.err;
}

TEST(CampaignResume, RefusesDamagedRows) {
  const fs::path dir = scratch_dir("campaign_damaged");
  const fs::path sc = write_scenario(dir, kMixed);
  run_campaign(options(sc, dir / "full"));
  const auto lines = lines_of(slurp((dir / "full" / "runs.csv").string()));
  auto refused = [&](const std::string& runs_csv, const std::string& fragment) {
    fs::remove_all(dir / "part");
    fs::create_directories(dir / "part");
    fs::copy_file(dir / "full" / "campaign.lock.json", dir / "part" / "campaign.lock.json");
    write_text(dir / "part" / "runs.csv", runs_csv);
    CampaignOptions o = options(sc, dir / "part");
    o.resume = true;
    try {
      run_campaign(o);
      ADD_FAILURE() << "accepted; expected " << fragment;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("runs.csv"), std::string::npos) << e.what();
    }
  };
  refused(lines[0] + "\n" + lines[1] + "\n" + lines[2] + "\n" + lines[1] + "\n", "appears twice");
  refused(lines[0] + "\n" + lines[1] + "\n3,1,2\n", "malformed row");
  std::string other = lines[2];
  other.replace(other.find(',') + 1, 1, "9");  // a different sampled value for run 1
  refused(lines[0] + "\n" + lines[1] + "\n" + other + "\n", "differ from this campaign");
  refused("run,something,else\n", "header differs");
}

TEST(CampaignCli, SigintKeepsCompleteRowsAndResumeCompletesThem) {
  const fs::path dir = scratch_dir("campaign_sigint");
  const fs::path sc = write_scenario(dir, std::string(kMixed));
  const std::string common =
      "campaign '" + sc.string() + "' --runs 1000 --set duration=30 --threads 2 --quiet";
  ASSERT_EQ(run_cli(common + " --out '" + (dir / "full").string() + "'", dir).code, 0);
  // Start it again in the background, interrupt it once some rows are written.
  const std::string out = (dir / "part").string();
  const std::string cmd = "exec '" + std::string(COXSWAIN_CLI_PATH) + "' " + common + " --out '" +
                          out + "' >'" + (dir / "o.txt").string() + "' 2>'" +
                          (dir / "e.txt").string() + "'";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  const fs::path runs = fs::path(out) / "runs.csv";
  for (int i = 0; i < 2000; ++i) {
    std::error_code ec;
    if (fs::exists(runs, ec) && lines_of(slurp(runs.string())).size() > 20) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  const std::string text = slurp(runs.string());
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the campaign ended before the signal";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');  // only complete lines
  const auto lines = lines_of(text);
  EXPECT_LT(lines.size(), 1001u);
  // Every row written is the full campaign's row of that run (the runs stopped while running
  // left no row: their successors may follow them, out of order).
  const auto full_lines = lines_of(slurp((dir / "full" / "runs.csv").string()));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], full_lines[0]);  // the header
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::size_t run = std::stoul(lines[i].substr(0, lines[i].find(',')));
    ASSERT_LT(run + 1, full_lines.size()) << lines[i];
    EXPECT_EQ(lines[i], full_lines[run + 1]) << "line " << i;
  }
  const CliResult resumed = run_cli(common + " --resume --out '" + out + "'", dir);
  EXPECT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(slurp(runs.string()), slurp((dir / "full" / "runs.csv").string()));
  EXPECT_EQ(slurp((fs::path(out) / "campaign.json").string()),
            slurp((dir / "full" / "campaign.json").string()));
}

// ---------------------------------------------------------------- bad input

TEST(CampaignCli, BadInputIsRefusedBeforeAnyRun) {
  struct Case {
    std::string campaign, args;
    std::vector<std::string> fragments;
  };
  const std::vector<Case> cases = {
      {"  vary:\n    initial_state.yy: {uniform: [0, 1]}\n",
       "",
       {"c.yaml:", "campaign.vary.initial_state.yy", "unknown key 'yy'", "did you mean 'y'"}},
      {"  grid:\n    controler.type: [aftc]\n",
       "",
       {"campaign.grid.controler.type", "unknown key 'controler'"}},
      {"  vary:\n    initial_state.y: {uniform: [5, 2]}\n",
       "",
       {"campaign.vary.initial_state.y.uniform", "found [5, 2]", "a < b", "inverted"}},
      {"  vary:\n    initial_state.y: {uniform: [2, 2]}\n",
       "",
       {"campaign.vary.initial_state.y.uniform", "empty"}},
      {"  vary:\n    initial_state.y: {uniform: [1]}\n",
       "",
       {"campaign.vary.initial_state.y.uniform", "found [1]", "expected [a, b]"}},
      {"  vary:\n    initial_state.y: {normal: [0, 0]}\n",
       "",
       {"campaign.vary.initial_state.y.normal", "sd > 0"}},
      {"  vary:\n    initial_state.y: {normal: [0, -1]}\n",
       "",
       {"campaign.vary.initial_state.y.normal", "found [0, -1]"}},
      {"  vary:\n    initial_state.y: {gauss: [0, 1]}\n",
       "",
       {"campaign.vary.initial_state.y", "found 'gauss'", "uniform", "normal", "choice"}},
      {"  vary:\n    initial_state.y: {uniform: [0, 1], normal: [0, 1]}\n",
       "",
       {"campaign.vary.initial_state.y", "expected a distribution"}},
      {"  vary:\n    controller.type: {choice: []}\n",
       "",
       {"campaign.vary.controller.type.choice", "non-empty list"}},
      {"  vary:\n    controller.type: {choice: [aftc, anc]}\n",
       "",
       {"campaign.vary.controller.type", "found 'anc'", "did you mean 'annc'"}},
      {"  grid:\n    controller.u_d: []\n", "", {"campaign.grid.controller.u_d", "non-empty list"}},
      {"  grid:\n    controller.u_d: [1, -1]\n",
       "",
       {"campaign.grid.controller.u_d", "found '-1'", "expected a number > 0"}},
      {"  vary:\n    vessel.m11: {uniform: [-5, 10]}\n",
       "",
       {"campaign.vary.vessel.m11", "found '-5'"}},
      {"  vary:\n    integrator.substeps: {uniform: [1, 4]}\n",
       "",
       {"campaign.vary.integrator.substeps", "an integer"}},
      {"  vari:\n    initial_state.y: {uniform: [0, 1]}\n",
       "",
       {"campaign.vari", "did you mean 'vary'"}},
      {"  runs: 0\n", "", {"campaign.runs", "found '0'"}},
      {"  seed: -3\n", "", {"campaign.seed", "found '-3'"}},
      {"  vary:\n    initial_state.y: {uniform: [0, 1]}\n", "--runs 0", {"--runs", "found '0'"}},
      {"  vary:\n    initial_state.y: {uniform: [0, 1]}\n  grid:\n    initial_state.y: [1]\n",
       "",
       {"campaign.vary.initial_state.y", "more than once"}},
      {"  grid:\n    initial_state.x: [" +
           [] {
             std::string s;
             for (int i = 0; i < 400; ++i) s.append(i ? "," : "").append(std::to_string(i));
             return s;
           }() +
           "]\n    initial_state.y: [" +
           [] {
             std::string s;
             for (int i = 0; i < 300; ++i) s.append(i ? "," : "").append(std::to_string(i));
             return s;
           }() +
           "]\n",
       "",
       {"campaign.grid", "120000 grid points", "cap of 100000", "--force"}},
  };
  const fs::path dir = scratch_dir("campaign_bad");
  for (const Case& c : cases) {
    SCOPED_TRACE(c.campaign + c.args);
    const fs::path sc = write_scenario(dir, c.campaign);
    const fs::path out = dir / "out";
    fs::remove_all(out);
    const CliResult r = run_cli(
        "campaign '" + sc.string() + "' --quiet --out '" + out.string() + "' " + c.args, dir);
    EXPECT_EQ(r.code, 2) << r.err;
    for (const auto& f : c.fragments)
      EXPECT_NE(r.err.find(f), std::string::npos) << f << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out / "runs.csv"));
  }
}

TEST(CampaignCli, EarlierResultsNeedForce) {
  const fs::path dir = scratch_dir("campaign_force");
  const fs::path sc =
      write_scenario(dir, "  runs: 2\n  vary:\n    initial_state.y: {uniform: [0, 1]}\n");
  const std::string args = "campaign '" + sc.string() + "' --set duration=5 --quiet --out '" +
                           (dir / "out").string() + "'";
  EXPECT_EQ(run_cli(args, dir).code, 0);
  const CliResult again = run_cli(args, dir);
  EXPECT_EQ(again.code, 4);
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  EXPECT_EQ(run_cli(args + " --force", dir).code, 0);
}

// The command of the campaign's speed criterion, on fewer and shorter runs: a shipped scenario
// without a campaign section gives the same runs.csv on one thread and on two (docs/performance.md
// measures the speed-up of the full command).
TEST(CampaignCli, ShippedScenarioSameRunsCsvOnOneAndTwoThreads) {
  const fs::path dir = scratch_dir("campaign_cli_threads");
  const std::string args = "campaign paper/straight-weak --runs 6 --set duration=10 --quiet";
  for (const char* t : {"1", "2"})
    ASSERT_EQ(run_cli(args + " --threads " + t + " --out '" + (dir / t).string() + "'", dir).code,
              0);
  const std::string one = slurp((dir / "1" / "runs.csv").string());
  EXPECT_EQ(one, slurp((dir / "2" / "runs.csv").string()));
  const auto lines = lines_of(one);
  ASSERT_EQ(lines.size(), 7u);
  // Six replicates of one scenario: the same metrics in every row, the run index aside.
  for (std::size_t i = 1; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i].substr(0, 2), std::to_string(i - 1) + ",");
    EXPECT_EQ(lines[i].substr(2), lines[1].substr(2));
  }
  EXPECT_NE(lines[1].find(",ok,"), std::string::npos) << lines[1];
  fs::remove_all(dir);
}

TEST(CampaignCli, GridAboveTheCapRunsWithForce) {
  const fs::path dir = scratch_dir("campaign_cap");
  CampaignOptions o =
      options(write_scenario(dir, "  grid:\n    initial_state.y: [1, 2, 3]\n"), dir / "out");
  o.grid_cap = 2;
  EXPECT_THROW(plan_campaign(o), ScenarioError);
  o.force = true;
  EXPECT_EQ(plan_campaign(o).total_runs, 3u);
}

// ---------------------------------------------------------------- MPI

#ifdef COXSWAIN_TEST_MPIEXEC
TEST(CampaignMpi, ShardedRunEqualsThreadedRun) {
  const fs::path dir = scratch_dir("campaign_mpi");
  const fs::path sc = write_scenario(dir, kMixed);
  const std::string args = "campaign '" + sc.string() + "' --runs 20 --set duration=5 --quiet";
  ASSERT_EQ(run_cli(args + " --threads 2 --out '" + (dir / "thr").string() + "'", dir).code, 0);
  const std::string cmd = std::string("'") + COXSWAIN_TEST_MPIEXEC +
                          "' --allow-run-as-root --oversubscribe -n 2 '" + COXSWAIN_CLI_PATH +
                          "' " + args + " --threads 1 --out '" + (dir / "mpi").string() + "' >'" +
                          (dir / "mpi.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp((dir / "mpi.txt").string());
  EXPECT_EQ(slurp((dir / "mpi" / "runs.csv").string()), slurp((dir / "thr" / "runs.csv").string()));
  EXPECT_EQ(slurp((dir / "mpi" / "campaign.json").string()),
            slurp((dir / "thr" / "campaign.json").string()));
}
#endif
