#include "coxswain/metrics/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace coxswain {
namespace {
/// Two successive steps of opposite sign, each larger than `step` (the chattering measure).
bool reverses(double before, double now, double step) {
  return (before > step && now < -step) || (before < -step && now > step);
}
}  // namespace

void MetricsAccumulator::add(double t, double x_e, double y_e, const Wrench& cmd,
                             const Wrench& applied, const Wrench& limited, double u, double u_d) {
  const double ax = std::abs(x_e), ay = std::abs(y_e);
  if (samples_ == 0) y0_sign_ = (y_e > 0.0) - (y_e < 0.0);
  m_.iea_xe += ax * h_;
  m_.iea_ye += ay * h_;
  m_.ise_ye += y_e * y_e * h_;
  m_.itae_ye += t * ay * h_;
  peak_xe_ = std::max(peak_xe_, ax);
  peak_ye_ = std::max(peak_ye_, ay);
  if (ax > kConvergenceFraction * peak_xe_) last_big_xe_ = t;
  if (ay > kConvergenceFraction * peak_ye_) last_big_ye_ = t;
  if (ax >= cfg_.settling_band) last_out_xe_ = t;
  if (ay >= cfg_.settling_band) last_out_ye_ = t;
  if (y0_sign_ != 0.0) m_.overshoot_ye = std::max(m_.overshoot_ye, -y0_sign_ * y_e);
  const bool sat_u = cmd.tau_u != limited.tau_u, sat_r = cmd.tau_r != limited.tau_r;
  if (!ring_ye_.empty()) {
    const std::size_t i = static_cast<std::size_t>(samples_) % ring_ye_.size();
    ring_ye_[i] = y_e;
    ring_sat_[i] = static_cast<unsigned char>(sat_u | (sat_r << 1));
    ring_motion_[i] = {applied.tau_u, applied.tau_r, u, u_d};
  } else if (t >= cfg_.tail_start) {
    if (tail_samples_ > 0) {  // an increment with both of its samples in the tail
      tail_tv_u_ += std::abs(applied.tau_u - prev_.tau_u);
      tail_tv_r_ += std::abs(applied.tau_r - prev_.tau_r);
    }
    tail_u_ += u;
    tail_u_d_ += u_d;
    ++tail_samples_;
    tail_sq_ += y_e * y_e;
    m_.max_abs_ye_tail = std::max(m_.max_abs_ye_tail, ay);
    tail_sat_u_ += sat_u;
    tail_sat_r_ += sat_r;
  }
  m_.max_abs_tau_u = std::max(m_.max_abs_tau_u, std::abs(applied.tau_u));
  m_.max_abs_tau_r = std::max(m_.max_abs_tau_r, std::abs(applied.tau_r));
  sat_u_ += sat_u;
  sat_r_ += sat_r;
  if (have_prev_) {
    const Wrench delta{applied.tau_u - prev_.tau_u, applied.tau_r - prev_.tau_r};
    m_.tv_tau_u += std::abs(delta.tau_u);
    m_.tv_tau_r += std::abs(delta.tau_r);
    // The first increment meets prev_delta_ = 0, which never counts: no pair yet.
    chatter_u_ += reverses(prev_delta_.tau_u, delta.tau_u, chatter_step_u_);
    chatter_r_ += reverses(prev_delta_.tau_r, delta.tau_r, chatter_step_r_);
    prev_delta_ = delta;
  }
  prev_ = applied;
  have_prev_ = true;
  last_t_ = t;
  ++samples_;
}

Metrics MetricsAccumulator::result() const {
  Metrics m = m_;
  if (samples_ > 0) {
    m.saturated_fraction_tau_u = static_cast<double>(sat_u_) / samples_;
    m.saturated_fraction_tau_r = static_cast<double>(sat_r_) / samples_;
    // Settled from the sample after the last one outside the band; never if the last was outside.
    if (last_out_xe_ < last_t_) m.settling_time_xe = last_out_xe_ < 0.0 ? 0.0 : last_out_xe_ + h_;
    if (last_out_ye_ < last_t_) m.settling_time_ye = last_out_ye_ < 0.0 ? 0.0 : last_out_ye_ + h_;
  }
  m.convergence_time_xe = last_big_xe_ < 0.0 ? 0.0 : std::min(last_big_xe_ + h_, last_t_);
  m.convergence_time_ye = last_big_ye_ < 0.0 ? 0.0 : std::min(last_big_ye_ + h_, last_t_);
  long tail_samples = tail_samples_;
  double tail_sq = tail_sq_;
  long tail_sat_u = tail_sat_u_, tail_sat_r = tail_sat_r_;
  double tail_tv_u = tail_tv_u_, tail_tv_r = tail_tv_r_, tail_u = tail_u_, tail_u_d = tail_u_d_;
  if (!ring_ye_.empty() && samples_ > 0) {
    // The last 20 % of the run as it ended: samples k = 0..K at t = k h with k h >= 0.8 K h.
    const long last = samples_ - 1;
    const long first = static_cast<long>(std::ceil(0.8 * static_cast<double>(last) - 1e-9));
    const long cap = static_cast<long>(ring_ye_.size());
    m.max_abs_ye_tail = 0.0;
    const long from = std::max(first, samples_ - cap);
    for (long k = from; k <= last; ++k) {
      const std::size_t i = static_cast<std::size_t>(k % cap);
      const double y = ring_ye_[i];
      const MotionSample& ms = ring_motion_[i];
      if (k > from) {
        const MotionSample& before = ring_motion_[static_cast<std::size_t>((k - 1) % cap)];
        tail_tv_u += std::abs(ms.tau_u - before.tau_u);
        tail_tv_r += std::abs(ms.tau_r - before.tau_r);
      }
      tail_u += ms.u;
      tail_u_d += ms.u_d;
      ++tail_samples;
      tail_sq += y * y;
      m.max_abs_ye_tail = std::max(m.max_abs_ye_tail, std::abs(y));
      tail_sat_u += ring_sat_[i] & 1;
      tail_sat_r += (ring_sat_[i] >> 1) & 1;
    }
  }
  if (tail_samples > 0) {
    m.rms_ye_tail = std::sqrt(tail_sq / static_cast<double>(tail_samples));
    m.saturated_fraction_tail_tau_u =
        static_cast<double>(tail_sat_u) / static_cast<double>(tail_samples);
    m.saturated_fraction_tail_tau_r =
        static_cast<double>(tail_sat_r) / static_cast<double>(tail_samples);
    const double duration = static_cast<double>(tail_samples) * h_;
    m.activity_tau_u = range_u_ > 0.0 ? tail_tv_u / duration / range_u_ : 0.0;
    m.activity_tau_r = range_r_ > 0.0 ? tail_tv_r / duration / range_r_ : 0.0;
    m.mean_u_tail = tail_u / static_cast<double>(tail_samples);  // NaN without speeds
    m.mean_u_d_tail = tail_u_d / static_cast<double>(tail_samples);
  }
  if (samples_ > 2) {  // N samples: N - 1 increments, N - 2 consecutive pairs
    m.chatter_tau_u = static_cast<double>(chatter_u_) / static_cast<double>(samples_ - 2);
    m.chatter_tau_r = static_cast<double>(chatter_r_) / static_cast<double>(samples_ - 2);
  }
  return m;
}

}  // namespace coxswain
