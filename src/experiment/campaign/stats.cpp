// campaign.json (stats.hpp).
#include "stats.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

#include "csv.hpp"
#include "plan.hpp"

namespace coxswain::detail {
using nlohmann::ordered_json;

namespace {

constexpr std::size_t kInvalidExamples = 5;

const char* kind_name(CampaignAxis::Kind k) {
  switch (k) {
    case CampaignAxis::Kind::uniform:
      return "uniform";
    case CampaignAxis::Kind::normal:
      return "normal";
    case CampaignAxis::Kind::choice:
      return "choice";
    case CampaignAxis::Kind::grid:
      return "grid";
  }
  return "?";
}

ordered_json axis_json(const CampaignAxis& a) {
  ordered_json j;
  j["key"] = a.key;
  switch (a.kind) {
    case CampaignAxis::Kind::uniform:
    case CampaignAxis::Kind::normal:
      j[kind_name(a.kind)] = {a.a, a.b};
      break;
    case CampaignAxis::Kind::choice:
    case CampaignAxis::Kind::grid:
      j[kind_name(a.kind)] = a.values;
      break;
  }
  return j;
}

}  // namespace

double percentile(const std::vector<double>& sorted, double p) {
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

Stats::Stats(const CampaignPlan& plan)
    : values(metric_names().size()),
      status_col(1 + plan.grid.size() + plan.vary.size()),
      warnings_col(plan.columns.size() - 1) {}

void Stats::add(const std::string& line) {
  split_csv(line, fields);
  if (fields.size() <= warnings_col) return;
  ++rows;
  const std::string& st = fields[status_col];
  std::uint64_t idx = 0;
  if (st != "ok" && failures.size() < kCampaignFailuresListed && parse_u64(fields[0], idx))
    failures.emplace_back(idx, st);
  // The warnings field: kinds joined by ';', each once (store.hpp, warning_kinds_field()).
  const std::string& w = fields[warnings_col];
  for (std::size_t b = 0; b < w.size();) {
    const std::size_t e = std::min(w.find(';', b), w.size());
    const std::string kind = w.substr(b, e - b);
    auto it =
        std::find_if(warned.begin(), warned.end(), [&](const auto& k) { return k.first == kind; });
    if (it == warned.end())
      warned.emplace_back(kind, 1);
    else
      ++it->second;
    b = e + 1;
  }
  if (st == "ok") {
    ++ok;
    for (std::size_t m = 0; m < values.size() && status_col + 1 + m < fields.size(); ++m) {
      const std::string& f = fields[status_col + 1 + m];
      double v = 0;
      if (f.empty()) continue;
      const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
      if (r.ec == std::errc() && std::isfinite(v)) values[m].push_back(v);
    }
  } else if (st == "diverged") {
    ++diverged;
  } else if (st == "faulted") {
    ++faulted;
  } else {
    ++invalid;
    if (invalid_runs.size() < kInvalidExamples && parse_u64(fields[0], idx))
      invalid_runs.push_back(idx);
  }
}

ordered_json spec_json(const CampaignPlan& plan) {
  ordered_json j;
  j["grid"] = ordered_json::array();
  for (const auto& a : plan.grid) j["grid"].push_back(axis_json(a));
  j["vary"] = ordered_json::array();
  for (const auto& a : plan.vary) j["vary"].push_back(axis_json(a));
  return j;
}

std::string campaign_json(const CampaignPlan& plan, Stats& st, bool complete,
                          CampaignResult& result) {
  ordered_json j;
  j["scenario"] = plan.name;
  j["scenario_file"] = plan.source;
  j["seed"] = plan.seed;
  j["runs"] = plan.total_runs;
  j["grid_points"] = plan.grid_points;
  j["runs_per_point"] = plan.runs_per_point;
  j["complete"] = complete;
  j["completed"] = st.rows;
  j["ok"] = st.ok;
  j["diverged"] = st.diverged;
  j["invalid"] = st.invalid;
  j["faulted"] = st.faulted;
  ordered_json warned = ordered_json::object();
  for (const auto& [kind, n] : st.warned) warned[kind] = n;
  j["warnings"] = warned;  // runs with at least one warning of each kind
  result.warned = st.warned;
  const ordered_json spec = spec_json(plan);
  j["grid"] = spec["grid"];
  j["vary"] = spec["vary"];
  ordered_json metrics = ordered_json::object();
  for (std::size_t m = 0; m < st.values.size(); ++m) {
    std::vector<double>& v = st.values[m];
    ordered_json s;
    s["n"] = v.size();
    if (v.empty()) {
      for (const char* k : {"mean", "std", "min", "p50", "p95", "max"}) s[k] = nullptr;
    } else {
      double sum = 0;
      for (const double x : v) sum += x;
      const double mean = sum / static_cast<double>(v.size());
      double ss = 0;
      for (const double x : v) ss += (x - mean) * (x - mean);
      std::sort(v.begin(), v.end());
      s["mean"] = mean;
      s["std"] = v.size() > 1 ? ordered_json(std::sqrt(ss / static_cast<double>(v.size() - 1)))
                              : ordered_json(nullptr);
      s["min"] = v.front();
      s["p50"] = percentile(v, 0.50);
      s["p95"] = percentile(v, 0.95);
      s["max"] = v.back();
    }
    metrics[metric_names()[m]] = s;
  }
  j["metrics"] = metrics;
  // The messages are not in runs.csv: recomputed, each run once.
  std::map<std::uint64_t, std::string> message_of;
  const auto message = [&](std::uint64_t idx) -> const std::string& {
    auto it = message_of.find(idx);
    if (it == message_of.end()) it = message_of.emplace(idx, evaluate_run(plan, idx).message).first;
    return it->second;
  };
  ordered_json inv = ordered_json::array();
  for (const std::uint64_t idx : st.invalid_runs) {
    const std::string& msg = message(idx);
    result.messages.push_back("run " + std::to_string(idx) + ": " + msg);
    inv.push_back({{"run", idx}, {"message", msg}});
  }
  j["invalid_examples"] = inv;
  ordered_json failures = ordered_json::array();
  for (const auto& [idx, status] : st.failures) {
    result.failures.push_back({idx, status, message(idx)});
    failures.push_back({{"run", idx}, {"status", status}, {"message", message(idx)}});
  }
  j["failures"] = failures;
  return j.dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace coxswain::detail
