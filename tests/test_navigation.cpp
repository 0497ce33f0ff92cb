// The navigation filter (docs/navigation.md): the chi-squared gate against published quantiles,
// the EKF's prediction and Joseph-form correction against their closed forms, delayed fusion
// against undelayed fusion of the same samples, outages, outliers, faults, consistency (NEES and
// NIS over 50 seeds) and the scenario section's validation.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "coxswain/core/math.hpp"
#include "coxswain/core/random.hpp"
#include "coxswain/experiment/run.hpp"
#include "coxswain/guidance/path_frame.hpp"
#include "coxswain/navigation/chi_squared.hpp"
#include "coxswain/navigation/navigation_filter.hpp"
#include "coxswain/scenario/scenario.hpp"
#include "coxswain/sensor/sensor_model.hpp"

using namespace coxswain;

namespace {

constexpr double kH = 0.01;

/// Settings of a filter for the unit tests: gnss-compass-like noise, the nominal model of the
/// paper's vessel.
NavigationSettings test_settings(long horizon_periods = 0) {
  NavigationParams p;
  SensorConfig c = find_sensor_preset("gnss-compass")->config;
  for (auto* ch : {&c.gnss, &c.heading, &c.velocity, &c.yaw_rate}) ch->latency = 0.0;
  NavigationSettings s = resolve_navigation(p, c, VesselParams{}, ActuatorLimits{}, kH);
  s.horizon_periods = horizon_periods;
  return s;
}

/// A state with every component non-zero: every entry of the model's Jacobian is exercised.
NavigationEkf::Vector busy_state() {
  return {3.0, -4.0, 0.8, 1.4, -0.2, 0.15, 0.05, -0.03, 0.01, 0.001, 0.5, -0.5};
}

/// The model's Jacobian F at x0 with input tau, by central differences of propagate().
Eigen::Matrix<double, NavigationEkf::kStates, NavigationEkf::kStates> model_jacobian(
    const NavigationSettings& s, const NavigationEkf::Vector& x0, const Wrench& tau) {
  constexpr int N = NavigationEkf::kStates;
  Eigen::Matrix<double, N, N> f;
  for (int j = 0; j < N; ++j) {
    NavigationEkf::Vector up = x0, down = x0;
    constexpr double e = 1e-6;
    up[j] += e;
    down[j] -= e;
    NavigationEkf::propagate(s, up, tau);
    NavigationEkf::propagate(s, down, tau);
    for (int i = 0; i < N; ++i) {
      double d = up[i] - down[i];
      if (i == NavigationEkf::kPsi) d = wrap_to_pi(d);
      f(i, j) = d / (2 * e);
    }
  }
  return f;
}

/// A smooth turning truth: surge 1.5 m/s, sway 0.1 m/s, a yaw rate that swings +-0.05 rad/s.
struct TurningTruth {
  std::vector<VesselState> at;
  explicit TurningTruth(long periods) {
    VesselState s{0.0, 0.0, 0.3, 1.5, 0.1, 0.0};
    for (long k = 0; k <= periods; ++k) {
      s.r = 0.05 * std::sin(0.1 * k * kH);
      at.push_back(s);
      s.x += kH * (s.u * std::cos(s.psi) - s.v * std::sin(s.psi));
      s.y += kH * (s.u * std::sin(s.psi) + s.v * std::cos(s.psi));
      s.psi = wrap_to_pi(s.psi + kH * s.r);
    }
  }
};

/// A noisy sample of channel c of the truth s (unit-test noise levels).
struct Samples {
  Rng rng{7};
  double gnss_sd = 1.0, heading_sd = 0.75 * kPi / 180.0, velocity_sd = 0.05, gyro_sd = 0.005;
  double n(double sd) { return sample_normal(rng, 0.0, sd); }
};

Measurement as_fix(const VesselState& s) {
  return {0.0, s.x, s.y, s.psi, s.u, s.v, s.r};
}

Scenario scenario(const std::string& yaml, const std::vector<std::string>& set = {}) {
  return load_scenario_text(yaml, "test.yaml", set);
}

/// The straight line of the paper's vessel under LOS-PID, and a turning waypoint mission.
const char* kStraight = R"(
duration: 120
control_period: 0.01
vessel: {preset: paper-usv}
initial_state: {x: 0, y: 5, psi_deg: 0, u: 1}
path: {type: straight, heading_deg: 45}
environment: {disturbance: {preset: paper-weak}}
controller: {type: los-pid, u_d: 1.0}
sensors: {preset: gnss-compass}
)";
const char* kTurning = R"(
duration: 120
control_period: 0.01
vessel: {preset: otter}
initial_state: {x: 0, y: -10, psi_deg: 0, u: 1.5}
path:
  type: waypoints
  points: [[0, 0], [60, 0], [60, 50], [0, 50], [0, 0]]
  corner_radius: 10
  acceptance_radius: 8
environment: {current: {speed: 0.2, direction_deg: 90}}
controller: {type: los-pid, u_d: 1.5, los_pid: {guidance: {law: ilos}}}
sensors: {preset: gnss-compass}
)";

/// Runs the scenario's closed loop and calls f(filter, truth at the filter's horizon period)
/// after each period once the horizon has reached period 1.
template <class F>
void run_filtered(const Scenario& s, F f) {
  auto controller = make_controller(s);
  ClosedLoop loop(s.loop, s.truth, s.initial, *controller);
  std::vector<VesselState> truth;
  do {
    truth.push_back(loop.state());
    const NavigationFilter* nav = loop.navigation();
    if (nav->horizon_period() >= 1) f(*nav, truth[static_cast<std::size_t>(nav->horizon_period())]);
  } while (loop.step());
}

}  // namespace

TEST(ChiSquared, QuantilesAreThePublishedOnes) {
  // Two degrees of freedom: the exponential's closed form, -2 ln(1 - p).
  EXPECT_NEAR(chi_squared_quantile(0.999, 2.0), -2.0 * std::log(0.001), 1e-9);
  // Abramowitz and Stegun (1964), Table 26.8, to its printed digits.
  EXPECT_NEAR(chi_squared_quantile(0.999, 1.0), 10.828, 5e-4);
  EXPECT_NEAR(chi_squared_quantile(0.95, 1.0), 3.841, 5e-4);
  EXPECT_NEAR(chi_squared_quantile(0.95, 10.0), 18.307, 5e-4);
  EXPECT_NEAR(chi_squared_quantile(0.05, 10.0), 3.940, 5e-4);
  EXPECT_NEAR(chi_squared_quantile(0.975, 100.0), 129.561, 5e-3);
  EXPECT_NEAR(chi_squared_quantile(0.025, 100.0), 74.222, 5e-3);
  for (double dof : {1.0, 2.0, 6.0, 300.0})
    for (double p : {0.025, 0.5, 0.975, 0.999})
      EXPECT_NEAR(chi_squared_cdf(chi_squared_quantile(p, dof), dof), p, 1e-10);
}

TEST(NavigationEkf, PredictionOfAStraightRunIsTheExactKinematics) {
  NavigationSettings s = test_settings();
  s.model = NavigationModel::kinematic;
  s.disturbance = false;
  NavigationEkf ekf(s);
  const VesselState v0{3.0, -2.0, 0.7, 1.2, -0.3, 0.0};
  ekf.reset(as_fix(v0));
  constexpr int kSteps = 1000;
  for (int k = 0; k < kSteps; ++k) ASSERT_TRUE(ekf.predict(Wrench{}));
  const double t = kSteps * kH;
  const VesselState v = ekf.vessel_state();
  const double scale = 1e-12 * kSteps;
  EXPECT_NEAR(v.x, v0.x + t * (v0.u * std::cos(v0.psi) - v0.v * std::sin(v0.psi)), scale);
  EXPECT_NEAR(v.y, v0.y + t * (v0.u * std::sin(v0.psi) + v0.v * std::cos(v0.psi)), scale);
  EXPECT_EQ(v.psi, v0.psi);
  // The position's variance grows as the integral of the velocity's: t^2 sigma_u^2 along the
  // heading at least, plus the heading's share.
  EXPECT_GT(ekf.covariance(NavigationEkf::kX, NavigationEkf::kX),
            s.initial_position_sd * s.initial_position_sd);
}

TEST(NavigationEkf, NominalPredictionFollowsEquationFive) {
  NavigationSettings s = test_settings();
  NavigationEkf ekf(s);
  const VesselState v0{0.0, 0.0, 0.0, 1.0, 0.2, 0.1};
  ekf.reset(as_fix(v0));
  const Wrench tau{50.0, -10.0};
  ASSERT_TRUE(ekf.predict(tau));
  const NominalAccel f = nominal_accel(s.nominal, v0.u, v0.v, v0.r);
  const VesselState v = ekf.vessel_state();
  EXPECT_NEAR(v.u, v0.u + kH * (f.f_u + tau.tau_u / s.nominal.m11), 1e-15);
  EXPECT_NEAR(v.v, v0.v + kH * f.f_v, 1e-15);
  EXPECT_NEAR(v.r, v0.r + kH * (f.f_r + tau.tau_r / s.nominal.m33), 1e-15);
}

TEST(NavigationEkf, CorrectionIsTheJosephFormOfTheTextbook) {
  NavigationSettings s = test_settings();
  NavigationEkf ekf(s);
  ekf.reset(as_fix({1.0, 2.0, 0.5, 1.0, 0.0, 0.0}));
  for (int k = 0; k < 50; ++k) ekf.predict(Wrench{10.0, 5.0});  // a covariance with couplings
  constexpr int N = NavigationEkf::kStates;
  using Mat = Eigen::Matrix<double, N, N>;
  Mat p0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) p0(i, j) = ekf.covariance(i, j);
  Eigen::Matrix<double, N, 1> x0;
  for (int i = 0; i < N; ++i) x0(i) = ekf.state()[i];
  const double z[2] = {x0(0) + 0.8, x0(1) - 0.5};
  ASSERT_EQ(ekf.fuse_gnss(z[0], z[1]), NavigationEkf::Fusion::fused);
  // The textbook: K = P H' (H P H' + R)^-1, x += K (z - H x), P = (I - K H) P (I - K H)' + K R K'.
  Eigen::Matrix<double, 2, N> hm = Eigen::Matrix<double, 2, N>::Zero();
  hm(0, NavigationEkf::kX) = hm(1, NavigationEkf::kY) = 1.0;
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() * s.gnss_sd * s.gnss_sd;
  const Eigen::Matrix<double, N, 2> k =
      p0 * hm.transpose() * (hm * p0 * hm.transpose() + r).inverse();
  const Eigen::Vector2d nu(z[0] - x0(0), z[1] - x0(1));
  const Eigen::Matrix<double, N, 1> x1 = x0 + k * nu;
  const Mat a = Mat::Identity() - k * hm;
  const Mat p1 = a * p0 * a.transpose() + k * r * k.transpose();
  for (int i = 0; i < N; ++i) {
    EXPECT_NEAR(ekf.state()[i], x1(i), 1e-12 * (1.0 + std::abs(x1(i)))) << "state " << i;
    for (int j = 0; j < N; ++j)
      EXPECT_NEAR(ekf.covariance(i, j), p1(i, j), 1e-12 * (1.0 + p0.norm())) << i << ", " << j;
  }
}

TEST(NavigationEkf, HeadingInnovationIsWrapped) {
  NavigationEkf ekf(test_settings());
  ekf.reset(as_fix({0.0, 0.0, kPi - 0.01, 1.0, 0.0, 0.0}));
  // A compass reading just across +-pi is 0.02 rad away, not 2 pi - 0.02.
  ASSERT_EQ(ekf.fuse_heading(-kPi + 0.01), NavigationEkf::Fusion::fused);
  const double psi = ekf.vessel_state().psi;
  EXPECT_GT(std::abs(psi), kPi - 0.01);  // moved towards the reading, across the cut
  EXPECT_LT(std::abs(wrap_to_pi(psi - kPi)), 0.011);
}

TEST(NavigationFilter, DelayedFusionEqualsUndelayedFusionOfTheSameSamples) {
  // Latencies 0.1 to 0.5 s: each sample reaches the delayed filter that many periods after it
  // was taken, and the undelayed one at once. Once the horizon has passed a period, the delayed
  // filter's state there is the undelayed filter's state of that period, to rounding.
  const long latency[kNavigationChannels] = {50, 10, 30, 20};  // gnss, heading, velocity, gyro
  constexpr long kHorizon = 50, kPeriods = 6000;
  NavigationFilter delayed(test_settings(kHorizon)), undelayed(test_settings(0));
  const TurningTruth truth(kPeriods);
  delayed.reset(as_fix(truth.at[0]));
  undelayed.reset(as_fix(truth.at[0]));
  Samples noise;
  struct Taken {
    NavigationChannel c;
    long k;
    double a, b;
  };
  std::vector<Taken> in_flight;
  std::vector<NavigationEkf::Vector> history{undelayed.horizon_filter().state()};
  double worst = 0.0;
  long compared = 0;
  for (long k = 1; k <= kPeriods; ++k) {
    const VesselState& s = truth.at[static_cast<std::size_t>(k)];
    std::vector<Taken> now;
    if (k % 20 == 0)
      now.push_back({NavigationChannel::gnss, k, s.x + noise.n(1.0), s.y + noise.n(1.0)});
    if (k % 10 == 0) now.push_back({NavigationChannel::heading, k, s.psi + noise.n(0.013), 0.0});
    if (k % 20 == 0)
      now.push_back({NavigationChannel::velocity, k, s.u + noise.n(0.05), s.v + noise.n(0.05)});
    now.push_back({NavigationChannel::yaw_rate, k, s.r + noise.n(0.005), 0.0});
    for (const Taken& t : now) {
      undelayed.add(t.c, t.k, t.a, t.b);
      in_flight.push_back(t);
    }
    for (auto it = in_flight.begin(); it != in_flight.end();) {
      if (it->k + latency[static_cast<int>(it->c)] == k) {
        delayed.add(it->c, it->k, it->a, it->b);
        it = in_flight.erase(it);
      } else {
        ++it;
      }
    }
    const Wrench input{20.0 * std::sin(0.01 * k), 5.0 * std::cos(0.02 * k)};
    undelayed.step(input);
    delayed.step(input);
    history.push_back(undelayed.horizon_filter().state());
    if (delayed.horizon_period() >= 1) {
      const auto& a = delayed.horizon_filter().state();
      const auto& b = history[static_cast<std::size_t>(delayed.horizon_period())];
      for (int i = 0; i < NavigationEkf::kStates; ++i)
        worst = std::max(worst, std::abs(a[i] - b[i]) / (1.0 + std::abs(b[i])));
      ++compared;
    }
  }
  EXPECT_EQ(delayed.horizon_period(), kPeriods - kHorizon);
  EXPECT_EQ(compared, kPeriods - kHorizon);
  EXPECT_LE(worst, 1e-12);
  // Every GNSS sample up to the horizon judged (fused or gated), none of those behind it.
  const auto judged = [](const NavigationChannelStats& c) { return c.fused + c.rejected; };
  EXPECT_EQ(judged(delayed.stats().channels[0]), (kPeriods - kHorizon) / 20);
  EXPECT_EQ(judged(undelayed.stats().channels[0]), kPeriods / 20);
}

TEST(NavigationFilter, ASingleFiftyMetreGnssJumpIsRejected) {
  NavigationFilter with_jump(test_settings()), without(test_settings());
  const TurningTruth truth(3000);
  with_jump.reset(as_fix(truth.at[0]));
  without.reset(as_fix(truth.at[0]));
  Samples a, b;  // the same noise for both
  for (long k = 1; k <= 3000; ++k) {
    const VesselState& s = truth.at[static_cast<std::size_t>(k)];
    for (auto* pair : {&a, &b}) (void)pair;
    const double gx = s.x + a.n(1.0), gy = s.y + a.n(1.0), gr = s.r + a.n(0.005);
    (void)b;
    if (k % 20 == 0) {
      if (k == 2000)
        with_jump.add(NavigationChannel::gnss, k, gx + 50.0, gy);
      else
        with_jump.add(NavigationChannel::gnss, k, gx, gy);
      if (k != 2000) without.add(NavigationChannel::gnss, k, gx, gy);
    }
    with_jump.add(NavigationChannel::yaw_rate, k, gr);
    without.add(NavigationChannel::yaw_rate, k, gr);
    with_jump.step(Wrench{});
    without.step(Wrench{});
    const double d = std::hypot(with_jump.estimate().x - without.estimate().x,
                                with_jump.estimate().y - without.estimate().y);
    ASSERT_LE(d, 0.1) << "at period " << k;
  }
  EXPECT_EQ(with_jump.stats().channels[0].rejected, 1);
  EXPECT_GE(without.stats().channels[0].fused, 148);
}

TEST(NavigationFilter, OutagePredictsOnlyAndItsCovarianceGrows) {
  NavigationFilter f(test_settings());
  const TurningTruth truth(2000);
  f.reset(as_fix(truth.at[0]));
  double last_trace = 0.0;
  for (long k = 1; k <= 2000; ++k) {
    f.add(NavigationChannel::yaw_rate, k, truth.at[static_cast<std::size_t>(k)].r);
    f.step(Wrench{});
    const double trace = f.horizon_filter().covariance(0, 0) + f.horizon_filter().covariance(1, 1);
    if (k > 1) {
      ASSERT_GT(trace, last_trace) << "period " << k;  // no position sample: it grows
    }
    last_trace = trace;
  }
  EXPECT_EQ(f.stats().channels[0].fused, 0);
}

TEST(NavigationFilter, ANonFiniteSampleIsCountedAndNeverHandedOn) {
  NavigationFilter f(test_settings());
  f.reset(as_fix({0.0, 0.0, 0.0, 1.0, 0.0, 0.0}));
  f.add(NavigationChannel::gnss, 1, std::nan(""), 0.0);
  f.add(NavigationChannel::heading, 1, INFINITY);
  f.step(Wrench{});
  EXPECT_EQ(f.stats().channels[0].invalid, 1);
  EXPECT_EQ(f.stats().channels[1].invalid, 1);
  EXPECT_FALSE(f.fault());
  // An input that overflows the prediction: the step is undone, the fault raised, the estimate
  // the last finite one.
  const Measurement before = f.estimate();
  f.step(Wrench{1e308, 1e308});
  f.step(Wrench{1e308, 1e308});
  EXPECT_TRUE(f.fault());
  EXPECT_GE(f.stats().fault_periods, 1);
  for (double v : {f.estimate().x, f.estimate().y, f.estimate().psi, f.estimate().u, f.estimate().v,
                   f.estimate().r})
    EXPECT_TRUE(std::isfinite(v));
  EXPECT_NEAR(f.horizon_filter().state()[NavigationEkf::kX], before.x, 1.0);
}

TEST(NavigationFilter, SampleTakenInTheFutureOrBehindTheHorizonIsRefused) {
  NavigationFilter f(test_settings(10));
  f.reset(as_fix({0.0, 0.0, 0.0, 1.0, 0.0, 0.0}));
  for (int k = 0; k < 30; ++k) f.step(Wrench{});
  f.add(NavigationChannel::gnss, 40, 1.0, 1.0);  // now is 30: taken in the future
  f.add(NavigationChannel::gnss, 15, 1.0, 1.0);  // the horizon is at 20
  EXPECT_EQ(f.stats().channels[0].invalid, 1);
  EXPECT_EQ(f.stats().channels[0].late, 1);
}

TEST(NavigationClosedLoop, AGnssOutageOfFifteenSecondsStaysInsideThreeSigma) {
  for (int seed = 1; seed <= 5; ++seed) {
    Scenario s = scenario(
        kStraight, {"sensors.seed=" + std::to_string(seed), "sensors.gnss.outages=[[60, 75]]"});
    double sd_start = 0.0, sd_last = 0.0, worst = 0.0;
    bool grows = true;
    run_filtered(s, [&](const NavigationFilter& f, const VesselState& truth) {
      const double t = static_cast<double>(f.horizon_period()) * kH;
      if (t < 60.0 || t > 75.0) return;
      const auto& x = f.horizon_filter().state();
      for (int i : {NavigationEkf::kX, NavigationEkf::kY}) {
        const double e = x[i] - (i == NavigationEkf::kX ? truth.x : truth.y);
        worst = std::max(worst, std::abs(e) / f.sd(i));
      }
      // With no fix the position's variance grows, second by second (a velocity sample, still
      // fused, takes a little of it back through their correlation within a second).
      if (f.horizon_period() % 100 != 0) return;
      const double sd = f.sd(NavigationEkf::kX);
      if (sd_start == 0.0) sd_start = sd;
      grows = grows && (sd_last == 0.0 || sd > sd_last);
      sd_last = sd;
    });
    EXPECT_LE(worst, 3.0) << "seed " << seed;
    EXPECT_TRUE(grows) << "seed " << seed;
    EXPECT_GT(sd_last, 1.2 * sd_start) << "seed " << seed;
  }
}

namespace {

/// Two-sided 95 % band of the average of n draws of a chi-squared variable with `dof` degrees
/// of freedom (Bar-Shalom, Li and Kirubarajan 2001, Estimation with Applications to Tracking and
/// Navigation, sec. 5.4.2).
bool in_band(double average, double dof, double n) {
  return average >= chi_squared_quantile(0.025, n * dof) / n &&
         average <= chi_squared_quantile(0.975, n * dof) / n;
}

struct Consistency {
  double nees_inside = 0.0, nees_mean = 0.0;
  double nis_inside[kNavigationChannels] = {};
};

/// The filter on a truth that follows its own process model (the paper's vessel under the
/// nominal model, white accelerations and random-walk unmodelled accelerations at the filter's
/// intensities), seen through the sensor model of `preset` (rates, latency, dropouts, noise):
/// ensemble averages over `seeds` runs of the NEES (6 states, at the horizon) and of each
/// channel's last NIS, once a second after a 20 s warm-up, and the share of them inside their
/// 95 % bands. `turning`: a yaw moment that swings the heading through +-60 degrees.
Consistency model_matched(const std::string& preset, bool turning, int seeds) {
  constexpr long kPeriods = 12000, kWarmup = 2000, kEvery = 100;
  SensorConfig sensors = find_sensor_preset(preset)->config;
  const NavigationSettings s =
      resolve_navigation(NavigationParams{}, sensors, VesselParams{}, ActuatorLimits{}, kH);
  using E = NavigationEkf;
  const double sd[E::kStates] = {0.0,
                                 0.0,
                                 0.0,
                                 s.accel_noise * std::sqrt(kH),
                                 s.accel_noise * std::sqrt(kH),
                                 s.yaw_accel_noise * std::sqrt(kH),
                                 s.disturbance_walk * std::sqrt(kH),
                                 s.disturbance_walk * std::sqrt(kH),
                                 s.yaw_disturbance_walk * std::sqrt(kH),
                                 0.0,
                                 0.0,
                                 0.0};
  const std::size_t samples = static_cast<std::size_t>((kPeriods - kWarmup) / kEvery);
  std::vector<double> nees(samples, 0.0);
  std::vector<std::array<double, kNavigationChannels>> nis(
      samples, std::array<double, kNavigationChannels>{});
  for (int seed = 1; seed <= seeds; ++seed) {
    sensors.seed = static_cast<std::uint64_t>(seed);
    SensorModel model(sensors, kH);
    NavigationFilter filter(s);
    Rng process(1000 + static_cast<std::uint64_t>(seed));
    E::Vector x{};
    x[E::kU] = 1.0;
    x[E::kDu] = sample_normal(process, 0.0, s.initial_disturbance_sd);
    x[E::kDv] = sample_normal(process, 0.0, s.initial_disturbance_sd);
    x[E::kDr] = sample_normal(process, 0.0, s.initial_yaw_disturbance_sd);
    const auto vessel = [&] {
      return VesselState{x[E::kX], x[E::kY], x[E::kPsi], x[E::kU], x[E::kV], x[E::kR]};
    };
    filter.reset(model.start(vessel()));
    std::vector<VesselState> truth{vessel()};
    Wrench tau{};
    for (long k = 0; k < kPeriods; ++k) {
      // The input over [k, k + 1): holding 1 m/s against the nominal damping, and the turns.
      const double psi_d = turning ? 1.05 * std::sin(2.0 * kPi * k * kH / 60.0) : 0.0;
      tau = {VesselParams{}.d11 * 1.0 - VesselParams{}.m11 * x[E::kDu],
             turning ? 80.0 * (wrap_to_pi(psi_d - x[E::kPsi])) - 80.0 * x[E::kR] : 0.0};
      E::propagate(s, x, tau);
      for (int i = 0; i < E::kStates; ++i)
        if (sd[i] > 0.0) x[i] += sample_normal(process, 0.0, sd[i]);
      x[E::kPsi] = wrap_to_pi(x[E::kPsi]);
      truth.push_back(vessel());
      const long now = k + 1;
      const Measurement m = model.measure(now, now * kH, vessel());
      if (model.fresh(0)) filter.add(NavigationChannel::gnss, model.gnss().held_period(), m.x, m.y);
      if (model.fresh(1))
        filter.add(NavigationChannel::heading, model.heading().held_period(), m.psi);
      if (model.fresh(2))
        filter.add(NavigationChannel::velocity, model.velocity().held_period(), m.u, m.v);
      if (model.fresh(3))
        filter.add(NavigationChannel::yaw_rate, model.yaw_rate().held_period(), m.r);
      filter.step(tau);
      const long hp = filter.horizon_period();
      if (hp >= kWarmup && hp % kEvery == 0 &&
          (hp - kWarmup) / kEvery < static_cast<long>(samples) &&
          hp == now - filter.horizon_periods()) {
        const std::size_t j = static_cast<std::size_t>((hp - kWarmup) / kEvery);
        nees[j] += filter.horizon_filter().nees(truth[static_cast<std::size_t>(hp)]);
        for (int c = 0; c < kNavigationChannels; ++c)
          nis[j][static_cast<std::size_t>(c)] +=
              filter.stats().channels[static_cast<std::size_t>(c)].last_nis;
      }
    }
  }
  Consistency out;
  const double n = seeds;
  const int dof[kNavigationChannels] = {2, 1, 2, 1};
  for (std::size_t j = 0; j < samples; ++j) {
    out.nees_inside += in_band(nees[j] / n, 6.0, n);
    out.nees_mean += nees[j] / n;
    for (int c = 0; c < kNavigationChannels; ++c)
      out.nis_inside[c] += in_band(nis[j][static_cast<std::size_t>(c)] / n, dof[c], n);
  }
  const double m = static_cast<double>(samples);
  out.nees_inside /= m;
  out.nees_mean /= m;
  for (double& x : out.nis_inside) x /= m;
  return out;
}

}  // namespace

class NavigationConsistency : public ::testing::TestWithParam<std::pair<const char*, bool>> {};

TEST_P(NavigationConsistency, AverageNeesAndNisOfFiftySeedsLieInTheirBands) {
  const auto [preset, turning] = GetParam();
  const Consistency c = model_matched(preset, turning, 50);
  // A consistent filter puts 95 % of the ensemble averages inside their 95 % bands; samples one
  // second apart are correlated, so the share observed is a noisy estimate of that: at least 90 %.
  constexpr double kShare = 0.90;
  const std::string what = std::string(preset) + (turning ? ", turning" : ", straight");
  EXPECT_GE(c.nees_inside, kShare) << what << ": NEES mean " << c.nees_mean;
  RecordProperty("nees_inside", std::to_string(c.nees_inside));
  RecordProperty("nees_mean", std::to_string(c.nees_mean));
  for (int ch = 0; ch < kNavigationChannels; ++ch)
    EXPECT_GE(c.nis_inside[ch], kShare)
        << what << ": NIS of " << navigation_channel_name(static_cast<NavigationChannel>(ch));
}

INSTANTIATE_TEST_SUITE_P(Presets, NavigationConsistency,
                         ::testing::Values(std::pair{"gnss-compass", false},
                                           std::pair{"gnss-compass", true},
                                           std::pair{"rtk-gnss-compass", false},
                                           std::pair{"rtk-gnss-compass", true}));

TEST(NavigationSettings, ThrustersWithDynamicsKeepTheNominalModelWithTheYawNoiseOfTheKinematic) {
  // auto is the nominal model for every vessel; where the force lags the command (thrusters
  // with dynamics of their own) only the white yaw acceleration differs: the kinematic model's
  // 0.1 a_r instead of 0.002 a_r, so that the gyro carries r (docs/navigation.md, "Process
  // noise").
  const SensorConfig sensors = find_sensor_preset("gnss-compass")->config;
  VesselParams v;
  ActuatorLimits limits;
  limits.tau_r_min = -150.0;
  limits.tau_r_max = 120.0;
  const NavigationSettings force =
      resolve_navigation(NavigationParams{}, sensors, v, limits, kH, true);
  const NavigationSettings lag =
      resolve_navigation(NavigationParams{}, sensors, v, limits, kH, false);
  EXPECT_EQ(force.model, NavigationModel::nominal);
  EXPECT_EQ(lag.model, NavigationModel::nominal);
  const double a_r = 150.0 / v.m33;
  EXPECT_DOUBLE_EQ(force.yaw_accel_noise, 0.002 * a_r);
  EXPECT_DOUBLE_EQ(lag.yaw_accel_noise, 0.1 * a_r);
  EXPECT_EQ(lag.accel_noise, force.accel_noise);
  EXPECT_EQ(lag.yaw_disturbance_walk, force.yaw_disturbance_walk);
  NavigationParams kinematic;
  kinematic.model = "kinematic";
  const NavigationSettings k = resolve_navigation(kinematic, sensors, v, limits, kH, false);
  EXPECT_EQ(k.model, NavigationModel::kinematic);
  EXPECT_DOUBLE_EQ(k.yaw_accel_noise, 0.1 * a_r);
  EXPECT_FALSE(k.disturbance);
}

TEST(NavigationClosedLoop, ClaimsNoMoreThanItKnowsOnTheScenariosItsDefaultsAreFor) {
  // In closed loop the truth is not the filter's model (a disturbance of sinusoids, the model
  // deviation, the Otter's 6-DOF hull in a current): the default process noise is sized to cover
  // them, so the NEES averages at most its upper band there (docs/navigation.md gives the
  // means: conservative, below 6, where the environment is calm).
  for (const char* yaml : {kStraight, kTurning}) {
    double sum = 0.0;
    long n = 0;
    for (int seed = 1; seed <= 10; ++seed) {
      const Scenario s = scenario(yaml, {"sensors.seed=" + std::to_string(seed)});
      run_filtered(s, [&](const NavigationFilter& f, const VesselState& truth) {
        if (f.horizon_period() * kH < 20.0) return;
        sum += f.horizon_filter().nees(truth);
        ++n;
      });
    }
    EXPECT_LE(sum / n, chi_squared_quantile(0.975, 60.0) / 10.0) << yaml;
  }
}

TEST(NavigationClosedLoop, OnByDefaultWithSensorsOffWithoutAndTheControllerSeesTheEstimate) {
  const Scenario plain = scenario("{duration: 5}");
  EXPECT_FALSE(plain.loop.navigation.enabled);
  EXPECT_FALSE(
      scenario("{duration: 5, sensors: {preset: gnss-compass}, navigation: {filter: none}}")
          .loop.navigation.enabled);
  const Scenario noisy = scenario(kStraight, {"duration=20"});
  ASSERT_TRUE(noisy.loop.navigation.enabled);
  const RunArtifacts run = run_scenario(noisy, "");
  const Recorder& rec = *run.recorder;
  // The controller's own cross-track error (y_e_meas) is that of the estimate at its theta,
  // eq. (10), not that of the raw fix.
  const std::size_t ye_meas = rec.column_index("y_e_meas"), theta = rec.column_index("theta"),
                    x_est = rec.column_index("x_est"), y_est = rec.column_index("y_est"),
                    x_meas = rec.column_index("x_meas");
  ASSERT_NE(x_est, Recorder::npos);
  double differs = 0.0;
  for (std::size_t row = 1; row < rec.rows(); ++row) {
    const double* d = rec.data().data() + row * rec.columns();
    const PathFrame f = path_frame(noisy.path, d[theta], d[x_est], d[y_est]);
    ASSERT_NEAR(f.y_e, d[ye_meas], 1e-9) << "row " << row;
    differs = std::max(differs, std::abs(d[x_est] - d[x_meas]));
  }
  EXPECT_GT(differs, 0.5);  // the raw 1 m fixes are not what the controller sees
  ASSERT_TRUE(run.result.navigation.has_value());
  EXPECT_LT(run.result.metrics.est_rms_position, 0.5);
}

TEST(NavigationClosedLoop, PerfectSensorsThroughTheFilterStayAtTheTruth) {
  const Scenario s = scenario(kStraight, {"duration=60", "sensors.preset=perfect"});
  const RunArtifacts run = run_scenario(s, "");
  // The floors of docs/navigation.md: 1 mm, 1e-4 rad.
  EXPECT_LT(run.result.metrics.est_rms_position, 0.01);
  EXPECT_LT(run.result.metrics.est_rms_heading, 0.01);
}

TEST(NavigationScenario, BadSettingsAreRefusedAtTheirKey) {
  const auto refused = [](const std::string& nav, const std::string& key, const std::string& what) {
    const std::string yaml =
        "{duration: 5, sensors: {preset: gnss-compass}, navigation: " + nav + "}";
    try {
      scenario(yaml);
      ADD_FAILURE() << nav << " was accepted";
    } catch (const ScenarioError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(key), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
      EXPECT_NE(msg.find("test.yaml"), std::string::npos) << msg;
    }
  };
  refused("{gnss_sd: -1}", "navigation.gnss_sd", "> 0");
  refused("{heading_sd_deg: -0.5}", "navigation.heading_sd_deg", "(0, 1000000]");
  refused("{initial_position_sd: 0}", "navigation.initial_position_sd", "> 0");
  refused("{gate_probability: 1}", "navigation.gate_probability", "(0, 1)");
  refused("{gate_probability: 0}", "navigation.gate_probability", "(0, 1)");
  refused("{horizon: 0.05}", "navigation.horizon", "shorter than the largest sensor latency");
  refused("{filter: ukf}", "navigation.filter", "ekf");
  refused("{gnss_noise: 1}", "navigation.gnss_noise", "unknown key");
  refused("{heading_sd: 0.01, heading_sd_deg: 0.5}", "navigation.heading_sd_deg", "not both");
}

TEST(NavigationScenario, FilterWithoutSensorsIsAllowedWithAWarning) {
  const Scenario s = scenario("{duration: 2, navigation: {filter: ekf}}");
  EXPECT_TRUE(s.loop.navigation.enabled);
  const RunArtifacts run = run_scenario(s, "");
  const bool warned = std::any_of(run.warnings.begin(), run.warnings.end(), [](const auto& w) {
    return w.find("perfect measurements") != std::string::npos;
  });
  EXPECT_TRUE(warned);
}

TEST(NavigationEkf, PredictionOfADenseCovarianceIsFPFtPlusQ) {
  // P = F P F' + Q on a covariance coupling every pair of states (the prediction touches only the
  // rows and columns F moves): F from central differences of the model, Q the process noise,
  // for both models.
  for (NavigationModel model : {NavigationModel::nominal, NavigationModel::kinematic}) {
    NavigationSettings s = test_settings();
    s.model = model;
    s.disturbance = model == NavigationModel::nominal;
    s.gyro_bias = s.gnss_bias = true;
    s.gyro_bias_sd = s.gnss_bias_sd = 1.0;
    NavigationEkf ekf(s);
    constexpr int N = NavigationEkf::kStates;
    const NavigationEkf::Vector x0 = busy_state();
    Eigen::Matrix<double, N, N> a;
    Rng rng(7);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) a(i, j) = sample_uniform(rng, -1.0, 1.0);
    const Eigen::Matrix<double, N, N> p0 =
        a * a.transpose() + Eigen::Matrix<double, N, N>::Identity();
    NavigationEkf::Matrix p{};
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) p[i * N + j] = p0(std::max(i, j), std::min(i, j));
    ekf.set(x0, p);
    const Wrench tau{30.0, -8.0};
    ASSERT_TRUE(ekf.predict(tau));
    const Eigen::Matrix<double, N, N> f = model_jacobian(s, x0, tau);
    Eigen::Matrix<double, N, N> q = Eigen::Matrix<double, N, N>::Zero();
    const double h = s.control_period;
    q(3, 3) = q(4, 4) = s.accel_noise * s.accel_noise * h;
    q(5, 5) = s.yaw_accel_noise * s.yaw_accel_noise * h;
    if (s.disturbance) {
      q(6, 6) = q(7, 7) = s.disturbance_walk * s.disturbance_walk * h;
      q(8, 8) = s.yaw_disturbance_walk * s.yaw_disturbance_walk * h;
    }
    q(9, 9) = s.gyro_bias_random_walk * s.gyro_bias_random_walk * h;
    q(10, 10) = q(11, 11) = s.gnss_bias_random_walk * s.gnss_bias_random_walk * h;
    const Eigen::Matrix<double, N, N> expected = f * p0 * f.transpose() + q;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        EXPECT_NEAR(ekf.covariance(i, j), expected(i, j), 1e-8 * (1.0 + std::abs(expected(i, j))))
            << i << ", " << j;
        EXPECT_EQ(ekf.covariance(i, j), ekf.covariance(j, i)) << i << ", " << j;
      }
  }
}

TEST(NavigationEkf, CovariancePredictionUsesTheModelsJacobian) {
  // F F' from central differences of the model against (P' - Q) / delta for P = delta I: the
  // prediction's Jacobian is the model's, with every state on.
  NavigationSettings s = test_settings();
  s.accel_noise = s.yaw_accel_noise = s.disturbance_walk = s.yaw_disturbance_walk = 1e-30;
  s.gyro_bias_random_walk = s.gnss_bias_random_walk = 1e-30;
  s.gyro_bias = s.gnss_bias = true;
  s.gyro_bias_sd = s.gnss_bias_sd = 1.0;
  NavigationEkf ekf(s);
  constexpr int N = NavigationEkf::kStates;
  const NavigationEkf::Vector x0 = busy_state();
  constexpr double kDelta = 1e-6;
  NavigationEkf::Matrix p{};
  for (int i = 0; i < N; ++i) p[i * N + i] = kDelta;
  ekf.set(x0, p);
  const Wrench tau{30.0, -8.0};
  ASSERT_TRUE(ekf.predict(tau));
  const Eigen::Matrix<double, N, N> f = model_jacobian(s, x0, tau);
  const Eigen::Matrix<double, N, N> ff = f * f.transpose();
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      EXPECT_NEAR(ekf.covariance(i, j) / kDelta, ff(i, j), 1e-6) << i << ", " << j;
}
