#pragma once
// The statistics of campaign.json, computed from runs.csv lines (docs/campaigns.md, "Outputs").
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coxswain/experiment/campaign.hpp"

namespace coxswain::detail {

/// Counts, and per metric the finite values of the ok rows, in row order.
struct Stats {
  std::uint64_t rows = 0, ok = 0, diverged = 0, invalid = 0, faulted = 0;
  std::vector<std::vector<double>> values;  // per metric, over ok rows, in row order
  std::vector<std::uint64_t> invalid_runs;  // the first few
  std::vector<std::pair<std::uint64_t, std::string>> failures;  // (run, status), the first few
  std::vector<std::pair<std::string, std::uint64_t>> warned;    // (kind, runs), in order of first
  std::size_t status_col = 0, warnings_col = 0;
  std::vector<std::string> fields, kinds;

  explicit Stats(const CampaignPlan& plan);
  void add(const std::string& line);
};

/// The p-quantile (p in [0, 1]) of non-empty sorted values, interpolated linearly between the
/// order statistics at (n - 1) p (Hyndman and Fan 1996, definition 7).
double percentile(const std::vector<double>& sorted, double p);

/// The grid and vary specification, as in campaign.json and campaign.lock.json.
nlohmann::ordered_json spec_json(const CampaignPlan& plan);

/// campaign.json (sorts `st`'s values). The messages of the first invalid runs, recomputed, are
/// appended to result.messages, the first failed runs with their recomputed messages to
/// result.failures, and the warning counts set in result.warned.
std::string campaign_json(const CampaignPlan& plan, Stats& st, bool complete,
                          CampaignResult& result);

}  // namespace coxswain::detail
