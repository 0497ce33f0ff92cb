#include "coxswain/navigation/navigation_filter.hpp"

#include <cmath>
#include <stdexcept>

#include "coxswain/core/math.hpp"

namespace coxswain {
namespace {

using E = NavigationEkf;

const NavigationSettings& checked(const NavigationSettings& s) {
  const std::string problem = navigation_settings_problem(s);
  if (!problem.empty()) throw std::invalid_argument("navigation." + problem);
  return s;
}

}  // namespace

const char* navigation_channel_name(NavigationChannel c) {
  switch (c) {
    case NavigationChannel::gnss:
      return "gnss";
    case NavigationChannel::heading:
      return "heading";
    case NavigationChannel::velocity:
      return "velocity";
    case NavigationChannel::yaw_rate:
      return "yaw_rate";
  }
  return "?";
}

long NavigationStats::rejected() const {
  long n = 0;
  for (const auto& c : channels) n += c.rejected;
  return n;
}

NavigationFilter::NavigationFilter(const NavigationSettings& s)
    : s_(checked(s)), ekf_(s), d_(s.horizon_periods) {
  // A channel delivers at most one sample a period, each waiting at most d_ periods.
  static_assert(
      kNavigationChannels * sizeof(Sample) + sizeof(Wrench) + sizeof(NavigationEkf::Vector) ==
          kNavigationBytesPerHorizonPeriod,
      "the history's size per period that the horizon's cap states");
  for (auto& p : pending_) p.ring.resize(static_cast<std::size_t>(d_ + 2));
  inputs_.resize(static_cast<std::size_t>(d_ + 1));
  if (s.actuator_lag > 0.0) lag_gain_ = 1.0 - std::exp(-s.control_period / s.actuator_lag);
  outputs_.resize(static_cast<std::size_t>(d_ + 1));
  reset(Measurement{});
}

void NavigationFilter::reset(const Measurement& fix) {
  ekf_.reset(fix);
  k_ = hp_ = 0;
  for (auto& p : pending_) p.head = p.count = 0;
  for (auto& w : inputs_) w = Wrench{};
  lagged_ = Wrench{};
  output_ = ekf_.state();
  checkpoint_x_ = ekf_.state();
  checkpoint_p_ = ekf_.covariance();
  shift_.fill(0.0);
  outputs_[0] = output_;
  const VesselState v = ekf_.vessel_state();
  estimate_ = {fix.t, v.x, v.y, v.psi, v.u, v.v, v.r};
  fault_ = false;
  stats_ = NavigationStats{};
}

void NavigationFilter::add(NavigationChannel c, long taken, double a, double b) {
  const int i = static_cast<int>(c);
  NavigationChannelStats& st = stats_.channels[i];
  ++st.received;
  if (taken == 0) return;  // the first fix, in the state since reset()
  // The sample arrives before the step to period k_ + 1: it may be of that period at the latest.
  if (taken > k_ + 1 || !std::isfinite(a) || !std::isfinite(b)) {
    ++st.invalid;
    return;
  }
  Pending& p = pending_[i];
  if (taken <= hp_ || p.count == p.ring.size()) {
    ++st.late;
    return;
  }
  // Kept in the order taken (a channel's samples arrive in order; one that does not is placed).
  const std::size_t n = p.ring.size();
  const auto at = [&](std::size_t i) -> Sample& {  // i < 2 n: no division
    return p.ring[p.head + i < n ? p.head + i : p.head + i - n];
  };
  std::size_t pos = p.count;
  while (pos > 0 && at(pos - 1).period > taken) {
    at(pos) = at(pos - 1);
    --pos;
  }
  at(pos) = Sample{taken, a, b};
  ++p.count;
}

void NavigationFilter::fuse_due(int channel) {
  Pending& p = pending_[channel];
  NavigationChannelStats& st = stats_.channels[channel];
  const std::size_t n = p.ring.size();
  while (p.count > 0 && p.ring[p.head].period <= hp_) {
    const Sample& smp = p.ring[p.head];
    if (smp.period == hp_) {
      E::Fusion f = E::Fusion::invalid;
      switch (static_cast<NavigationChannel>(channel)) {
        case NavigationChannel::gnss:
          f = ekf_.fuse_gnss(smp.a, smp.b);
          break;
        case NavigationChannel::heading:
          f = ekf_.fuse_heading(smp.a);
          break;
        case NavigationChannel::velocity:
          f = ekf_.fuse_velocity(smp.a, smp.b);
          break;
        case NavigationChannel::yaw_rate:
          f = ekf_.fuse_yaw_rate(smp.a);
          break;
      }
      if (f == E::Fusion::fused) {
        ++st.fused;
        p.rejected_since = -1;
      }
      if (f == E::Fusion::rejected) {
        ++st.rejected;
        if (p.rejected_since < 0) p.rejected_since = smp.period;
        const double run = static_cast<double>(smp.period - p.rejected_since) * s_.control_period;
        if (run >= s_.restart_time) {
          restart(channel, smp);
          ++st.restarts;
          p.rejected_since = -1;
        }
      }
      if (f == E::Fusion::invalid) ++st.invalid;
      if (f != E::Fusion::invalid) {
        st.last_nis = ekf_.last_nis();
        st.last_period = smp.period;
        st.nis_sum += st.last_nis;
      }
    } else {
      ++st.late;  // (not reached: add() refuses a sample the horizon has passed)
    }
    p.head = p.head + 1 == n ? 0 : p.head + 1;
    --p.count;
  }
}

void NavigationFilter::restart(int channel, const Sample& smp) {
  switch (static_cast<NavigationChannel>(channel)) {
    case NavigationChannel::gnss:
      ekf_.restart_gnss(smp.a, smp.b);
      break;
    case NavigationChannel::heading:
      ekf_.restart_heading(smp.a);
      break;
    case NavigationChannel::velocity:
      ekf_.restart_velocity(smp.a, smp.b);
      break;
    case NavigationChannel::yaw_rate:
      ekf_.restart_yaw_rate(smp.a);
      break;
  }
}

void NavigationFilter::advance_horizon() {
  const Wrench& input = inputs_[static_cast<std::size_t>(hp_) % inputs_.size()];
  const bool predicted = ekf_.predict(input);
  ++hp_;
  constexpr NavigationChannel order[] = {NavigationChannel::yaw_rate, NavigationChannel::heading,
                                         NavigationChannel::velocity, NavigationChannel::gnss};
  for (NavigationChannel c : order) fuse_due(static_cast<int>(c));
  // Every period the cheap check (finite, a positive diagonal), every kFullCheck periods the
  // Cholesky factorization; a failed check goes back to the last checkpoint that passed the
  // factorization, at most kFullCheck periods old (docs/reliability.md). The estimate handed on
  // is never that of a failed check.
  if (!predicted || !ekf_.plausible()) {
    ekf_.restore(checkpoint_x_, checkpoint_p_);
    fault_ = true;
  } else if (hp_ % kFullCheck == 0) {
    if (ekf_.healthy()) {
      checkpoint_x_ = ekf_.state();
      checkpoint_p_ = ekf_.covariance();
    } else {
      ekf_.restore(checkpoint_x_, checkpoint_p_);
      fault_ = true;
    }
  }
}

const Measurement& NavigationFilter::step(const Wrench& command) {
  // The force over [k, k + 1): the command through the actuators' first-order lag, held.
  lagged_.tau_u += lag_gain_ * (command.tau_u - lagged_.tau_u);
  lagged_.tau_r += lag_gain_ * (command.tau_r - lagged_.tau_r);
  const Wrench& input = lagged_;
  inputs_[static_cast<std::size_t>(k_) % inputs_.size()] = input;
  ++k_;
  fault_ = false;
  while (hp_ < k_ - d_) advance_horizon();
  if (fault_) ++stats_.fault_periods;
  if (d_ == 0) {
    output_ = ekf_.state();
  } else {
    // The output predictor: one period on with the latest input, then shifted by the difference
    // between the horizon's state and the output state of the horizon's period.
    E::propagate(s_, output_, input);
    const std::size_t n = outputs_.size();
    for (int i = 0; i < E::kStates; ++i)
      outputs_[static_cast<std::size_t>(k_) % n][i] = output_[i] - shift_[i];
    if (hp_ == k_ - d_) {
      const E::Vector& then = outputs_[static_cast<std::size_t>(hp_) % n];
      const E::Vector& x = ekf_.state();
      for (int i = 0; i < E::kStates; ++i) {
        double e = x[i] - (then[i] + shift_[i]);
        if (i == E::kPsi) e = wrap_to_pi(e);
        shift_[i] += e;
        output_[i] += e;
      }
      output_[E::kPsi] = wrap_to_pi(output_[E::kPsi]);
    }
  }
  estimate_ = {static_cast<double>(k_) * s_.control_period,
               output_[E::kX],
               output_[E::kY],
               output_[E::kPsi],
               output_[E::kU],
               output_[E::kV],
               output_[E::kR]};
  return estimate_;
}

double NavigationFilter::sd(int state) const {
  return std::sqrt(ekf_.covariance(state, state));
}

}  // namespace coxswain
