#pragma once
// A campaign's output directory: runs.csv (appended to as runs complete, checked and completed on
// --resume), campaign.lock.json (its fingerprint) and campaign.json (docs/campaigns.md, "Outputs"
// and "Interrupting and resuming").
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "coxswain/experiment/campaign.hpp"
#include "engine.hpp"
#include "stats.hpp"

namespace coxswain::detail {

inline constexpr const char* kRunsCsv = "runs.csv";
inline constexpr const char* kCampaignJson = "campaign.json";
inline constexpr const char* kLockJson = "campaign.lock.json";

/// The runs still to do: `holes` (missing below the highest row found), then [tail, total).
struct Todo {
  std::vector<std::uint64_t> holes;
  std::uint64_t tail = 0, total = 0;
  std::uint64_t size() const { return holes.size() + (total - tail); }
  std::uint64_t at(std::uint64_t pos) const {
    return pos < holes.size() ? holes[pos] : tail + (pos - holes.size());
  }
};

/// What runs.csv held when the campaign started (nothing for a new one).
struct Existing {
  std::uint64_t rows = 0, ok = 0, diverged = 0, invalid = 0, faulted = 0;
  bool sorted = true;
  std::uint64_t last_index = 0;
  Todo todo;
};

/// campaign.lock.json of a plan.
std::string lock_json(const CampaignPlan& plan);

/// dir's campaign.lock.json as a JSON object. Throws ScenarioError with `missing` when there is
/// none, and a located message ending in `damaged` when it cannot be read or parsed.
nlohmann::ordered_json read_lock(const std::string& dir, const std::string& damaged,
                                 const std::string& missing);

/// Checks that dir holds this very campaign: every field of its lock equal to the plan's (each
/// difference named, followed by `advice`). Throws ScenarioError.
void check_lock(const CampaignPlan& plan, const std::string& dir, const std::string& damaged,
                const std::string& advice);

/// runs.csv being written: appended to, flushed after every batch.
class RunsFile {
 public:
  RunsFile(std::string path, bool sorted, std::uint64_t last_index, bool have_rows);
  ~RunsFile();
  RunsFile(const RunsFile&) = delete;
  RunsFile& operator=(const RunsFile&) = delete;
  void append(std::uint64_t index, const std::string& line);
  void flush();
  void close();
  bool sorted() const { return sorted_; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  bool sorted_;
  std::uint64_t last_;
  bool have_rows_;
};

/// The runs.csv line of run `index` (without the newline): index, grid and vary values, status,
/// the metrics in metric_names() order (empty where NaN; all empty for an invalid run), the fault
/// periods (empty for an invalid run) and the kinds of the run's warnings, each once, joined by
/// ';' (warning_kinds_field()).
std::string runs_line(const CampaignPlan& plan, std::uint64_t index, const EvaluationRow& row);

/// The distinct kinds of `kinds`, in order of first appearance, joined by ';'.
std::string warning_kinds_field(const std::vector<std::string>& kinds);

/// The engine's sink of a campaign: each row, at its run index, into runs.csv (or into the
/// statistics in memory), with the counts and the progress callback.
class RunsWriter final : public RowSink {
 public:
  RunsWriter(const CampaignPlan& plan, const Todo& todo, RunsFile* file, Stats* memory,
             CampaignProgress& progress,
             const std::function<void(const CampaignProgress&)>& callback);
  void deliver(std::uint64_t position, EvaluationRow& row) override;
  void batch_end() override;

 private:
  const CampaignPlan& plan_;
  const Todo& todo_;
  RunsFile* file_;
  Stats* memory_;
  CampaignProgress& p_;
  const std::function<void(const CampaignProgress&)>& callback_;
  bool dirty_ = false;
};

/// Everything rank 0 (or a lone process) sets up before the runs: outputs and the todo list.
struct Setup {
  Existing existing;
  std::unique_ptr<RunsFile> file;
  std::string dir;
};

/// Prepares out_dir: a new campaign (refusing earlier results without --force), or the one to
/// resume (its lock checked, its rows checked and the missing runs listed).
Setup prepare(const CampaignPlan& plan, const CampaignOptions& opt);

/// After the runs: runs.csv in order, campaign.json from it (or from `memory` without out_dir).
void finish(const CampaignPlan& plan, Setup& s, Stats* memory, CampaignResult& result);

/// The counts before this invocation's first run.
CampaignProgress initial_progress(const CampaignPlan& plan, const Existing& ex,
                                  const CampaignOptions& opt);

}  // namespace coxswain::detail
