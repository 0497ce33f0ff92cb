// What the commands of the CLI share (cli_support.hpp).
#include "cli_support.hpp"

#include <cmath>
#include <cstdio>
#include <new>
#include <stdexcept>
#include <system_error>

#include "coxswain/experiment/output.hpp"
#include "coxswain/scenario/diagnostics.hpp"

namespace coxswain::cli {

/// Input problems are ScenarioErrors and output problems OutputErrors, each with a located
/// message; the library throws nothing else on user input (tests/test_error_paths.cpp). What
/// remains is running out of memory or threads, or a defect of coxswain, which says so.
int report(std::exception_ptr e, bool print) {
  auto say = [&](const std::string& text) {
    if (print) std::fprintf(stderr, "error: %s\n", text.c_str());
  };
  try {
    std::rethrow_exception(e);
  } catch (const ScenarioError& x) {
    say(x.what());
    return kInvalid;
  } catch (const OutputError& x) {
    say(x.what());
    return kOutputError;
  } catch (const std::bad_alloc&) {
    say("out of memory");
    return kOutputError;
  } catch (const std::system_error& x) {
    say(std::string("the system refused a resource: ") + x.code().message());
    return kOutputError;
  } catch (const std::exception& x) {
    say(std::string("internal error (a defect of coxswain; please report it): ") + x.what());
    return kOutputError;
  } catch (...) {
    say("internal error (a defect of coxswain; please report it)");
    return kOutputError;
  }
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

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

namespace {
extern "C" void on_stop_signal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void ProgressBar::update(const ProgressCounts& p) {
  if (!on_) return;
  const auto now = Clock::now();
  if (drawn_ && p.done_now < p.todo_now && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  drawn_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(p.done_now) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(p.todo_now - p.done_now) / rate : -1.0;
  const double frac = p.total ? static_cast<double>(p.done) / static_cast<double>(p.total) : 1.0;
  constexpr int kWidth = 28;
  const int fill = static_cast<int>(frac * kWidth);
  std::string bar(static_cast<std::size_t>(fill), '#');
  bar.append(static_cast<std::size_t>(kWidth - fill), '.');
  std::fprintf(
      stderr,
      "\r[%s] %llu/%llu %3.0f%%  %.1f runs/s  ETA %s  faulted %llu  diverged %llu  invalid %llu ",
      bar.c_str(), static_cast<unsigned long long>(p.done),
      static_cast<unsigned long long>(p.total), 100.0 * frac, rate, clock_text(eta).c_str(),
      static_cast<unsigned long long>(p.faulted), static_cast<unsigned long long>(p.diverged),
      static_cast<unsigned long long>(p.invalid));
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

}  // namespace coxswain::cli
