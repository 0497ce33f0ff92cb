#pragma once
// Performance metrics, accumulated online once per control period so that they do not depend on
// the recording decimation. Definitions in docs/metrics.md.
#include <algorithm>
#include <limits>
#include <optional>
#include <vector>

#include "coxswain/core/types.hpp"
#include "coxswain/vessel/vessel_model.hpp"

namespace coxswain {

/// The metrics of a run (docs/outputs.md): error integrals, settling and convergence times, tail
/// statistics, saturation, total variation and chattering of the inputs, and the navigation
/// filter's errors.
struct Metrics {
  double iea_xe = 0.0;   ///< integral of |x_e| dt (m s): the paper's IEA (Tables 1-4)
  double iea_ye = 0.0;   ///< integral of |y_e| dt (m s)
  double ise_ye = 0.0;   ///< integral of y_e^2 dt (m^2 s)
  double itae_ye = 0.0;  ///< integral of t |y_e| dt (m s^2)
  std::optional<double> settling_time_xe;  ///< time after which |x_e| stays below the band (s)
  std::optional<double> settling_time_ye;  ///< time after which |y_e| stays below the band (s)
  /// Time after which |e| stays below 5 % of its peak over the run (s): a scale-free convergence
  /// time, used for the paper's "converges n seconds faster" claims (docs/outputs.md).
  double convergence_time_xe = 0.0;
  double convergence_time_ye = 0.0;  ///< the same for y_e (s)
  double overshoot_ye =
      0.0;  ///< largest excursion of y_e past the path, opposite the start side (m)
  double rms_ye_tail = 0.0;               ///< over the last 20 % of the run (m)
  double max_abs_ye_tail = 0.0;           ///< (m)
  double max_abs_tau_u = 0.0;             ///< applied (N)
  double max_abs_tau_r = 0.0;             ///< applied (N m)
  double saturated_fraction_tau_u = 0.0;  ///< share of periods with the command outside the limits
  double saturated_fraction_tau_r = 0.0;  ///< the same for tau_r
  double saturated_fraction_tail_tau_u = 0.0;  ///< the same over the last 20 % of the run
  double saturated_fraction_tail_tau_r = 0.0;  ///< the same for tau_r
  double tv_tau_u = 0.0;  ///< total variation sum |tau_u[k+1] - tau_u[k]| of the applied input (N)
  double tv_tau_r = 0.0;  ///< (N m)
  /// Chattering: the share of consecutive increment pairs (Delta_{k-1}, Delta_k) of the applied
  /// input, Delta_k = tau[k] - tau[k-1], that change sign with both steps larger than
  /// kChatterStepFraction of the limit range (max - min). 1 for an input alternating between its
  /// limits every period, 0 for any smooth input (docs/outputs.md).
  double chatter_tau_u = 0.0;
  double chatter_tau_r = 0.0;  ///< the same for tau_r
  /// Activity of each input over the last 20 % of the run: the total variation of the applied
  /// input there over the tail's duration and over the limit range (max - min; the Otter's box
  /// is its achievable range on each axis), in 1/s. 0.1 is one sweep of the whole range every
  /// ten seconds (docs/outputs.md).
  double activity_tau_u = 0.0;
  double activity_tau_r = 0.0;  ///< the same for tau_r (1/s)
  /// The mean true surge speed over the last 20 % of the run (m/s), and the mean of the speed the
  /// path asks for at the controller's path variable there (u_d, or the speed profile of a
  /// waypoint path, guidance/speed_profile.hpp); NaN when no speeds were given.
  double mean_u_tail = std::numeric_limits<double>::quiet_NaN();
  double mean_u_d_tail = std::numeric_limits<double>::quiet_NaN();  ///< (m/s)
  /// The navigation filter's estimate against the truth, over every period (NaN without the
  /// filter, null in summary.json): RMS of the position error's length (m), of the heading
  /// error (deg), and the samples its innovation gate rejected (docs/navigation.md).
  double est_rms_position = std::numeric_limits<double>::quiet_NaN();
  double est_rms_heading =
      std::numeric_limits<double>::quiet_NaN();  ///< RMS of the heading error (deg)
  double est_rejected =
      std::numeric_limits<double>::quiet_NaN();  ///< samples the innovation gate rejected
  /// Every run: the length of the true track (m) and the propulsive energy spent (J): the
  /// integral of |tau_u u_r| + |tau_r r| (the 3-DOF vessels, u_r the surge through the water) or
  /// of the two propellers' |T_i (u_r - y_i r)| (the Otter), docs/outputs.md.
  double distance_sailed = 0.0;
  double energy = 0.0;  ///< (J)
  /// Waypoint paths (NaN otherwise, null in summary.json): 1 when the last waypoint was reached,
  /// else 0; the time it was (s; NaN if not); the waypoints reached and missed.
  double mission_completed = std::numeric_limits<double>::quiet_NaN();
  double mission_time = std::numeric_limits<double>::quiet_NaN();       ///< (s)
  double waypoints_reached = std::numeric_limits<double>::quiet_NaN();  ///< count
  double waypoints_missed = std::numeric_limits<double>::quiet_NaN();   ///< count
};

inline constexpr double kConvergenceFraction = 0.05;
inline constexpr double kChatterStepFraction = 0.05;

/// What the metrics are taken over.
struct MetricsConfig {
  double settling_band = 0.1;  ///< (m)
  double tail_start = 0.0;     ///< time from which the tail statistics are taken (s)
  /// > 0 for a run that may end before its duration (path.end stop): the tail is the last 20 %
  /// of the run as it ended, t >= 0.8 t_end, kept in rings of this many periods (at least a fifth
  /// of the run's periods, plus 2) instead of t >= tail_start.
  long tail_ring = 0;
};

/// Accumulates Metrics from one sample per control period (left Riemann sums with step h).
/// `limits` are those the applied input is clamped into (the chattering measure's scale).
class MetricsAccumulator {
 public:
  /// An accumulator for control period h (s) and those limits.
  MetricsAccumulator(MetricsConfig cfg, double h, const ActuatorLimits& limits)
      : cfg_(cfg),
        h_(h),
        chatter_step_u_(kChatterStepFraction * (limits.tau_u_max - limits.tau_u_min)),
        chatter_step_r_(kChatterStepFraction * (limits.tau_r_max - limits.tau_r_min)),
        range_u_(limits.tau_u_max - limits.tau_u_min),
        range_r_(limits.tau_r_max - limits.tau_r_min),
        ring_ye_(static_cast<std::size_t>(std::max(0L, cfg.tail_ring))),
        ring_sat_(static_cast<std::size_t>(std::max(0L, cfg.tail_ring))),
        ring_motion_(static_cast<std::size_t>(std::max(0L, cfg.tail_ring))) {}
  /// One period: the errors, the command and the input that acted. A period counts as saturated
  /// where `cmd` differs from `limited`, the command brought into the limits (eq. 6's box, or a
  /// thruster vessel's achievable set); the 5-argument form takes limited = applied, true for
  /// the 3-DOF plant, where the input acts unchanged once clamped.
  void add(double t, double x_e, double y_e, const Wrench& cmd, const Wrench& applied) {
    add(t, x_e, y_e, cmd, applied, applied);
  }
  /// One period, with `limited` the command brought into the limits (see the 5-argument form).
  void add(double t, double x_e, double y_e, const Wrench& cmd, const Wrench& applied,
           const Wrench& limited) {
    add(t, x_e, y_e, cmd, applied, limited, kNoSpeed, kNoSpeed);
  }
  /// One period with the true surge speed u and the speed the path asks for u_d (m/s): the
  /// tail's mean_u_tail and mean_u_d_tail.
  void add(double t, double x_e, double y_e, const Wrench& cmd, const Wrench& applied,
           const Wrench& limited, double u, double u_d);
  /// Finishes the tail and saturation statistics.
  Metrics result() const;

 private:
  MetricsConfig cfg_;
  double h_;
  Metrics m_;
  long samples_ = 0, tail_samples_ = 0, sat_u_ = 0, sat_r_ = 0, tail_sat_u_ = 0, tail_sat_r_ = 0;
  double tail_sq_ = 0.0;
  double y0_sign_ = 0.0;
  bool have_prev_ = false;
  Wrench prev_{};
  // Chattering: the step threshold, the last increment, the reversals counted.
  double chatter_step_u_, chatter_step_r_;
  Wrench prev_delta_{};
  long chatter_u_ = 0, chatter_r_ = 0;
  // Activity and progress over the tail: the ranges, the tail's TV and sums of u and u_d.
  static constexpr double kNoSpeed = std::numeric_limits<double>::quiet_NaN();
  double range_u_, range_r_;
  double tail_tv_u_ = 0.0, tail_tv_r_ = 0.0, tail_u_ = 0.0, tail_u_d_ = 0.0;
  double last_out_xe_ = -1.0, last_out_ye_ = -1.0;  // last time outside the band
  // Running peaks and the last time |e| exceeded 5 % of the running peak. Exact for the final
  // peak: every sample before the peak's time is earlier than the peak, which itself exceeds.
  double peak_xe_ = 0.0, peak_ye_ = 0.0;
  double last_big_xe_ = -1.0, last_big_ye_ = -1.0;
  double last_t_ = 0.0;
  // tail_ring > 0: the last periods' |y_e| and saturation flags (bit 0 tau_u, bit 1 tau_r).
  std::vector<double> ring_ye_;
  std::vector<unsigned char> ring_sat_;
  struct MotionSample {
    double tau_u, tau_r, u, u_d;  // the applied input, the surge speed and the path's speed
  };
  std::vector<MotionSample> ring_motion_;
};

}  // namespace coxswain
