#pragma once
// What the commands of the CLI share: exit codes, the mapping of exceptions to them, the stop
// signals and the progress bar of long commands (campaign, field).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

namespace coxswain::cli {

inline constexpr int kOk = 0, kInvalid = 2, kDiverged = 3, kOutputError = 4, kFaulted = 5;

/// The message and exit code of an exception that ends a command (printed to stderr if `print`).
int report(std::exception_ptr e, bool print = true);

/// "a,b, c" -> {"a", "b", "c"} (spaces dropped, empty items skipped).
std::vector<std::string> split_list(const std::string& s);

/// Set by SIGINT and SIGTERM once install_stop_handlers() ran; g_signal is the signal.
extern std::atomic<bool> g_stop;
extern volatile std::sig_atomic_t g_signal;

/// SIGINT and SIGTERM stop a long command after the running runs; a second one ends it at once.
void install_stop_handlers();

/// What the progress bar shows.
struct ProgressCounts {
  std::uint64_t total = 0;     // runs of the whole job
  std::uint64_t done = 0;      // runs with a result (earlier invocations included)
  std::uint64_t done_now = 0;  // completed by this invocation
  std::uint64_t todo_now = 0;  // this invocation set out to complete
  std::uint64_t faulted = 0, diverged = 0, invalid = 0;
};

/// The progress bar on stderr: runs done, rate and ETA; redrawn at most 10 times a second.
class ProgressBar {
 public:
  using Clock = std::chrono::steady_clock;
  explicit ProgressBar(bool on) : on_(on), start_(Clock::now()) {}
  void update(const ProgressCounts& p);
  void finish();

 private:
  bool on_, drawn_ = false;
  Clock::time_point start_, last_;
};

}  // namespace coxswain::cli
