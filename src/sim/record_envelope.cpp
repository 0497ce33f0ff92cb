#include "coxswain/sim/record_envelope.hpp"

#include <cmath>
#include <limits>

namespace coxswain {

const std::vector<std::string>& enveloped_inputs() {
  static const std::vector<std::string> names = {"tau_u_cmd", "tau_r_cmd", "tau_u", "tau_r"};
  return names;
}

std::vector<std::string> envelope_columns(const std::vector<std::string>& quantities) {
  std::vector<std::string> cols;
  cols.reserve(2 * quantities.size());
  for (const auto& q : quantities) {
    cols.push_back(q + "_min");
    cols.push_back(q + "_max");
  }
  return cols;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A NaN opens its quantity's window at (+inf, -inf), which any number narrows; the comparisons
// below never take a NaN in (they are minsd and maxsd, with no library call of std::fmin).
void open_into(double* low, double* high, std::span<const double> values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    const bool nan = std::isnan(values[i]);
    low[i] = nan ? kInf : values[i];
    high[i] = nan ? -kInf : values[i];
  }
}

// Separate arrays that alias nothing: the compiler turns this loop into packed minpd, maxpd.
void widen_into(double* __restrict low, double* __restrict high, const double* __restrict values,
                std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const double v = values[i];
    low[i] = v < low[i] ? v : low[i];
    high[i] = v > high[i] ? v : high[i];
  }
}

}  // namespace

WindowEnvelope::WindowEnvelope(std::size_t quantities) : low_(quantities), high_(quantities) {}

void WindowEnvelope::open(double* pairs, std::span<const double> inputs,
                          std::span<const double> signals) {
  pairs_ = pairs;
  open_into(low_.data(), high_.data(), inputs);
  open_into(low_.data() + inputs.size(), high_.data() + inputs.size(), signals);
}

void WindowEnvelope::widen(std::span<const double> inputs, std::span<const double> signals) {
  widen_into(low_.data(), high_.data(), inputs.data(), inputs.size());
  widen_into(low_.data() + inputs.size(), high_.data() + inputs.size(), signals.data(),
             signals.size());
}

void WindowEnvelope::close() {
  if (!pairs_) return;
  for (std::size_t i = 0; i < low_.size(); ++i) {
    const bool all_nan = low_[i] > high_[i];  // still (+inf, -inf): no number in the window
    pairs_[2 * i] = all_nan ? std::nan("") : low_[i];
    pairs_[2 * i + 1] = all_nan ? std::nan("") : high_[i];
  }
  pairs_ = nullptr;
}

}  // namespace coxswain
