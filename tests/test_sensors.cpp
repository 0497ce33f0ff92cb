// The measurement model (docs/model.md, "Sensors"): statistics of the noise and the bias random
// walk against their configuration, exact latency and update-rate timing, dropout rates, seeding,
// the perfect case, and the closed loop under a realistic sensor set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "coxswain/control/aftc.hpp"
#include "coxswain/core/math.hpp"
#include "coxswain/experiment/run.hpp"
#include "coxswain/sensor/sensor_model.hpp"

using namespace coxswain;

namespace {

// Statistical bounds are this many standard errors of the estimate: a correct model fails one
// with probability below 1e-6 (and, the streams being seeded, the outcome is fixed).
constexpr double kSigmas = 5.0;
constexpr double kH = 0.01;  // control period of the unit tests (s)

SensorChannelConfig noisy(double sd) {
  SensorChannelConfig c;
  c.noise_sd = sd;
  return c;
}

/// Runs a two-component channel for `periods` periods on a truth signal truth(k) and collects
/// the held sample's first component and the freshness flag at each period.
struct Trace {
  std::vector<double> held, held2;
  std::vector<bool> fresh;
};
template <class Truth>
Trace run_channel(SensorChannel& ch, long periods, Truth truth) {
  Trace tr;
  double x[2] = {truth(0), -truth(0)};
  ch.start(x);
  for (long k = 0; k < periods; ++k) {
    x[0] = truth(k);
    x[1] = -truth(k);
    tr.fresh.push_back(ch.update(k, x));
    tr.held.push_back(ch.held()[0]);
    tr.held2.push_back(ch.held()[1]);
  }
  return tr;
}

}  // namespace

TEST(SensorNoise, SampleMeanAndStandardDeviationMatchTheConfiguration) {
  constexpr double kSd = 0.7, kTruth = 3.0;
  constexpr long kN = 100000;
  SensorChannel ch(noisy(kSd), 2, false, kH, 42, "gnss");
  const Trace tr = run_channel(ch, kN, [](long) { return kTruth; });
  for (const auto* comp : {&tr.held, &tr.held2}) {
    const double truth = comp == &tr.held ? kTruth : -kTruth;
    double s = 0, ss = 0;
    for (double v : *comp) {
      s += v - truth;
      ss += (v - truth) * (v - truth);
    }
    const double mean = s / kN;
    const double sd = std::sqrt((ss - kN * mean * mean) / (kN - 1));
    EXPECT_LT(std::abs(mean), kSigmas * kSd / std::sqrt(kN));  // standard error of the mean
    // Standard error of the sample sd of a normal sample: sd / sqrt(2 (N - 1)).
    EXPECT_LT(std::abs(sd - kSd), kSigmas * kSd / std::sqrt(2.0 * (kN - 1)));
  }
  // The two components are independent: their sample correlation is within 5 / sqrt(N) of 0.
  double sxy = 0;
  for (long k = 0; k < kN; ++k) sxy += (tr.held[k] - kTruth) * (tr.held2[k] + kTruth);
  EXPECT_LT(std::abs(sxy / kN / (kSd * kSd)), kSigmas / std::sqrt(kN));
}

TEST(SensorNoise, HeadingNoiseIsAddedThenWrapped) {
  SensorChannel ch(noisy(0.2), 1, true, kH, 3, "heading");
  const double near_pi = kPi - 0.05;
  double psi[] = {near_pi};
  ch.start(psi);
  long wrapped = 0;
  for (long k = 0; k < 2000; ++k) {
    ch.update(k, psi);
    const double m = ch.held()[0];
    ASSERT_GT(m, -kPi);
    ASSERT_LE(m, kPi);
    wrapped += m < 0.0;
    // The error, taken modulo 2 pi, is the noise: small, never a 2 pi jump.
    ASSERT_LT(std::abs(wrap_to_pi(m - near_pi)), 10 * 0.2);
  }
  // P(noise > 0.05) = P(z > 0.25) = 0.40 of the samples wrap past pi.
  EXPECT_NEAR(wrapped / 2000.0, 0.40, kSigmas * std::sqrt(0.4 * 0.6 / 2000));
}

TEST(SensorBias, RandomWalkVarianceGrowsLinearlyAtTheConfiguredIntensity) {
  constexpr double kSigmaB = 0.3;  // unit / sqrt(s)
  constexpr double kBias0 = 1.5;
  constexpr int kChannels = 4000;  // independent realisations (seeds)
  constexpr long kPeriods = 2001;  // 20 s at h = 0.01, sampled at 10 Hz
  const long checkpoints[] = {500, 1000, 2000};
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
  SensorChannelConfig c;
  c.rate = 10.0;
  c.bias = {kBias0, 0.0};
  c.bias_random_walk = kSigmaB;
  for (int m = 0; m < kChannels; ++m) {
    SensorChannel ch(c, 1, false, kH, 1000 + m, "gnss");
    double zero[] = {0.0};
    ch.start(zero);
    int i = 0;
    for (long k = 0; k < kPeriods && i < 3; ++k) {
      ch.update(k, zero);
      if (k == checkpoints[i]) {
        ASSERT_EQ(ch.held()[0], ch.bias()[0]);  // no white noise: the sample is the bias
        sum[i] += ch.bias()[0];
        sum2[i] += ch.bias()[0] * ch.bias()[0];
        ++i;
      }
    }
  }
  for (int i = 0; i < 3; ++i) {
    const double t = checkpoints[i] * kH;
    const double expected_var = kSigmaB * kSigmaB * t;  // Var b(t) = sigma_b^2 t
    const double mean = sum[i] / kChannels;
    const double var = (sum2[i] - kChannels * mean * mean) / (kChannels - 1);
    SCOPED_TRACE("t = " + std::to_string(t));
    EXPECT_LT(std::abs(mean - kBias0), kSigmas * std::sqrt(expected_var / kChannels));
    // Standard error of a normal sample variance: var sqrt(2 / (M - 1)).
    EXPECT_LT(std::abs(var - expected_var),
              kSigmas * expected_var * std::sqrt(2.0 / (kChannels - 1)));
  }
}

TEST(SensorLatency, DelaysAKnownSignalByExactlyTheConfiguredTime) {
  const auto signal = [](long k) { return std::sin(0.37 * k * kH) + k * kH; };
  SensorChannelConfig c;
  c.latency = 0.25;  // 25 periods
  SensorChannel ch(c, 2, false, kH, 1, "gnss");
  ASSERT_EQ(ch.delay_periods(), 25);
  const Trace tr = run_channel(ch, 1000, signal);
  for (long k = 0; k < 1000; ++k) {
    // Before the first delayed sample arrives, the initial fix (the truth at 0) is held.
    ASSERT_EQ(tr.held[k], signal(k >= 25 ? k - 25 : 0)) << "k = " << k;
    ASSERT_EQ(tr.fresh[k], k >= 25);
  }
}

TEST(SensorLatency, ALatencyBetweenPeriodsTakesTheLastStateAtOrBeforeTMinusLatency) {
  // The controller at t holds the truth of the last control instant <= t - latency: the delay in
  // periods is ceil(latency / h), and a latency that is a multiple of h is exact in spite of
  // rounding (0.03 / 0.01 = 2.9999999999999996, 0.07 / 0.01 = 7.000000000000001).
  const std::pair<double, long> cases[] = {{0.013, 2}, {0.03, 3}, {0.07, 7}, {0.0, 0}, {0.01, 1}};
  for (const auto& [latency, periods] : cases) {
    SensorChannelConfig c;
    c.latency = latency;
    c.noise_sd = 1e-3;  // not perfect, so that the delay line runs
    EXPECT_EQ(SensorChannel(c, 1, false, kH, 1, "yaw_rate").delay_periods(), periods) << latency;
  }
}

TEST(SensorRate, SamplesAreHeldBetweenUpdates) {
  const auto signal = [](long k) { return 0.5 * k; };
  SensorChannelConfig c;
  c.rate = 5.0;      // every 20 periods
  c.latency = 0.1;   // 10 periods
  c.noise_sd = 0.0;  // rate and latency alone: no error
  SensorChannel ch(c, 2, false, kH, 1, "gnss");
  const Trace tr = run_channel(ch, 2000, signal);
  for (long k = 0; k < 2000; ++k) {
    const long sampled = k >= 10 ? (k - 10) / 20 * 20 : 0;  // last sample period <= k - 10
    ASSERT_EQ(tr.held[k], signal(sampled)) << "k = " << k;
    ASSERT_EQ(tr.fresh[k], k >= 10 && (k - 10) % 20 == 0) << "k = " << k;
  }
  EXPECT_EQ(ch.stats().taken, 100);  // t = 0, 0.2, ..., 19.8
}

TEST(SensorRate, ARateThatIsNotADivisorOfTheControlRateKeepsItsMeanRate) {
  SensorChannelConfig c;
  c.rate = 3.0;  // 33.33 periods per sample
  c.noise_sd = 1e-3;
  SensorChannel ch(c, 1, false, kH, 1, "yaw_rate");
  double x[] = {0.0};
  ch.start(x);
  std::vector<long> taken_at;
  for (long k = 0; k <= 1000; ++k)
    if (ch.update(k, x)) taken_at.push_back(k);
  // Sample j at the first period at or after j / 3 s: ceil(100 j / 3).
  ASSERT_EQ(taken_at.size(), 31u);  // t = 0 ... 10 s
  for (std::size_t j = 0; j < taken_at.size(); ++j)
    EXPECT_EQ(taken_at[j], static_cast<long>(std::ceil(100.0 * j / 3.0 - 1e-9))) << j;
}

TEST(SensorDropout, SamplesAreLostIndependentlyAtTheConfiguredRate) {
  constexpr double kP = 0.2;
  constexpr long kN = 100000;
  SensorChannelConfig c;
  c.dropout_probability = kP;
  c.noise_sd = 0.1;
  SensorChannel ch(c, 1, false, kH, 9, "velocity");
  double x[] = {0.0};
  ch.start(x);
  long lost = 0, lost_after_lost = 0;
  bool previous_lost = false;
  for (long k = 0; k < kN; ++k) {
    const bool is_lost = !ch.update(k, x);  // every period a sample, delivered at once unless lost
    lost += is_lost;
    if (previous_lost) lost_after_lost += is_lost;
    previous_lost = is_lost;
  }
  EXPECT_NEAR(static_cast<double>(lost) / kN, kP, kSigmas * std::sqrt(kP * (1 - kP) / kN));
  // Independence: a loss right after a loss is no more likely than any loss (no bursts).
  EXPECT_NEAR(static_cast<double>(lost_after_lost) / lost, kP,
              kSigmas * std::sqrt(kP * (1 - kP) / lost));
  EXPECT_EQ(ch.stats().taken, kN);
  EXPECT_EQ(ch.stats().dropped, lost);
  EXPECT_EQ(ch.stats().delivered, kN - lost);
}

TEST(SensorDropout, AScheduledOutageDeliversNothingTakenInsideIt) {
  SensorChannelConfig c;
  c.rate = 10.0;
  c.noise_sd = 0.01;
  ASSERT_TRUE(c.add_outage(1.0, 2.0));
  SensorChannel ch(c, 2, false, kH, 1, "gnss");
  const Trace tr = run_channel(ch, 300, [](long k) { return 0.1 * k; });
  for (long k = 0; k < 300; ++k) {
    const bool in_outage = k >= 100 && k < 200;
    ASSERT_EQ(tr.fresh[k], k % 10 == 0 && !in_outage) << "k = " << k;
    if (in_outage) {
      ASSERT_EQ(tr.held[k], tr.held[99]);  // the sample of t = 0.9 s is held
    }
  }
  EXPECT_EQ(ch.stats().outage, 10);
}

TEST(SensorSeeding, SameSeedSameOutputDifferentSeedDifferent) {
  const SensorConfig preset = find_sensor_preset("gnss-compass")->config;
  const VesselState truth{1.0, 2.0, 0.3, 1.0, 0.1, 0.02};
  auto trace = [&](std::uint64_t seed, const SensorConfig& base) {
    SensorConfig c = base;
    c.seed = seed;
    SensorModel m(c, kH);
    std::vector<double> out;
    m.start(truth);
    for (long k = 0; k < 500; ++k) {
      const Measurement y = m.measure(k, k * kH, truth);
      out.insert(out.end(), {y.x, y.y, y.psi, y.u, y.v, y.r});
    }
    return out;
  };
  EXPECT_EQ(trace(7, preset), trace(7, preset));
  const auto a = trace(7, preset), b = trace(8, preset);
  long differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != b[i];
  EXPECT_EQ(differ, static_cast<long>(a.size()));  // continuous noise: no sample coincides
  // Streams are per channel: a change to the heading leaves the GNSS noise as it was.
  SensorConfig other = preset;
  other.heading.noise_sd *= 2.0;
  const auto c = trace(7, other);
  for (std::size_t i = 0; i < a.size(); i += 6) {
    ASSERT_EQ(a[i], c[i]);          // x
    ASSERT_NE(a[i + 2], c[i + 2]);  // psi
  }
}

TEST(SensorSeeding, GoldenNoiseIsTheSameEverywhere) {
  // The first GNSS samples of seed 1 around a zero truth: what every platform must produce
  // (xoshiro256**, SplitMix64 keys, the portable normal sampler, no FMA contraction).
  SensorChannel ch(noisy(1.0), 2, false, kH, 1, "gnss");
  double zero[] = {0.0, 0.0};
  ch.start(zero);
  std::vector<double> got;
  for (long k = 0; k < 3; ++k) {
    ch.update(k, zero);
    got.insert(got.end(), {ch.held()[0], ch.held()[1]});
  }
  const std::vector<double> expected = {0.95161595992427561, 1.501048075219225,
                                        0.13943836655206085, -0.2589479952088018,
                                        -1.3493185113216917, -0.72807922177055584};
  EXPECT_EQ(got, expected);
}

TEST(SensorModel, OffAndPerfectGiveExactlyTheTruth) {
  const VesselState truth{-3.0, 4.5, -0.0, 1.2, -0.0, 0.01};
  SensorConfig off;
  SensorModel model(off, kH);
  EXPECT_FALSE(model.enabled());
  const Measurement y = model.measure(5, 0.05, truth);
  EXPECT_EQ(y.t, 0.05);
  EXPECT_EQ(y.x, truth.x);
  EXPECT_EQ(y.psi, truth.psi);
  EXPECT_TRUE(std::signbit(y.psi));  // not even the sign of a zero changes
  EXPECT_TRUE(std::signbit(y.v));

  // A closed loop with every channel perfect (and no navigation filter between) is the closed
  // loop without sensors, bit for bit, and its measured columns are the true ones.
  const Scenario plain = load_scenario("paper/curve-strong", {"duration=40"});
  const Scenario perfect = load_scenario(
      "paper/curve-strong", {"duration=40", "sensors.preset=perfect", "navigation.filter=none"});
  ASSERT_TRUE(perfect.loop.sensors.enabled);
  for (const char* type : {"aftc", "los-pid"}) {
    SCOPED_TRACE(type);
    const RunArtifacts a = run_scenario(plain, type), b = run_scenario(perfect, type);
    EXPECT_EQ(a.result.final_state.x, b.result.final_state.x);
    EXPECT_EQ(a.result.final_state.y, b.result.final_state.y);
    EXPECT_EQ(a.result.final_state.psi, b.result.final_state.psi);
    EXPECT_EQ(a.result.metrics.iea_ye, b.result.metrics.iea_ye);
    EXPECT_EQ(a.result.metrics.tv_tau_r, b.result.metrics.tv_tau_r);
    const Recorder& rec = *b.recorder;
    ASSERT_EQ(a.recorder->column_index("x_meas"), Recorder::npos);
    for (const auto& [truth_col, meas_col] :
         {std::pair{"x", "x_meas"}, std::pair{"psi", "psi_meas"}, std::pair{"v", "v_meas"},
          std::pair{"r", "r_meas"}, std::pair{"y_e", "y_e_meas"}}) {
      const std::size_t i = rec.column_index(truth_col), j = rec.column_index(meas_col);
      ASSERT_NE(j, Recorder::npos) << meas_col;
      for (std::size_t row = 0; row < rec.rows(); ++row)
        ASSERT_EQ(rec.data()[row * rec.columns() + i], rec.data()[row * rec.columns() + j])
            << meas_col << " row " << row;
    }
  }
}

TEST(SensorModel, InvalidConfigurationsThrowNamingTheField) {
  SensorConfig c;
  c.enabled = true;
  c.gnss.rate = 200.0;  // above 1 / h = 100 Hz
  EXPECT_THROW(SensorModel(c, kH), std::invalid_argument);
  try {
    SensorModel m(c, kH);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.gnss.rate"), std::string::npos) << e.what();
  }
  c.gnss.rate = 100.0;  // exactly the control rate is allowed
  EXPECT_NO_THROW(SensorModel(c, kH));
  c.heading.latency = -0.1;
  EXPECT_THROW(SensorModel(c, kH), std::invalid_argument);
  c.heading.latency = 0.0;
  c.velocity.noise_sd = -1.0;
  EXPECT_THROW(SensorModel(c, kH), std::invalid_argument);
  c.enabled = false;  // off: never validated, never used
  EXPECT_NO_THROW(SensorModel(c, kH));
}

TEST(SensorClosedLoop, LosPidAndAftcFollowTheStraightLineUnderRealisticGnssNoise) {
  // The gnss-compass preset (docs/model.md): 1 m GNSS white noise per axis at 5 Hz with 0.1 s
  // latency and 1 % dropouts, 0.75 deg heading noise at 10 Hz, 0.05 m/s velocity noise at 5 Hz,
  // 0.005 rad/s gyro noise. Paper gains, paper straight line under weak interference.
  for (std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const std::vector<std::string> sets = {"sensors.preset=gnss-compass",
                                           "sensors.seed=" + std::to_string(seed)};
    const Scenario s = load_scenario("paper/straight-weak", sets);
    // LOS-PID follows the line with a true tail error below half the GNSS noise: its loop
    // averages the 5 Hz position noise over its bandwidth.
    const RunArtifacts pid = run_scenario(s, "los-pid");
    ASSERT_EQ(pid.result.status, RunStatus::ok);
    EXPECT_LT(pid.result.metrics.rms_ye_tail, 0.5 * s.loop.sensors.gnss.noise_sd);
    EXPECT_EQ(pid.result.metrics.saturated_fraction_tau_r, 0.0);
    // AFTC with the paper's gains stays near the line (within twice the initial 5 m offset over
    // the last 20 %), but no closer than about the GNSS noise: its finite-time laws turn the
    // noise into a yaw moment at its limits (docs/model.md, "Sensors and the controllers").
    const RunArtifacts aftc = run_scenario(s, "aftc");
    ASSERT_EQ(aftc.result.status, RunStatus::ok);
    EXPECT_LT(aftc.result.metrics.max_abs_ye_tail, 2.0 * 5.0);
    // With an RTK fix (2 cm) and the same heading, speed and rate sensors, AFTC meets the paper
    // case's bound (rms y_e tail below 0.05 m under weak interference).
    const Scenario rtk =
        load_scenario("paper/straight-weak",
                      {"sensors.preset=rtk-gnss-compass", "sensors.seed=" + std::to_string(seed)});
    const RunArtifacts aftc_rtk = run_scenario(rtk, "aftc");
    ASSERT_EQ(aftc_rtk.result.status, RunStatus::ok);
    EXPECT_LT(aftc_rtk.result.metrics.rms_ye_tail, 0.05);
  }
}

// What docs/model.md and aftc.hpp say about the sideslip: with the sensor
// model off, AFTC's `beta_source: measured` puts the TRUE sideslip atan2(v, u) of the state into
// delta (eq. 24); only with sensors on does it differ from the truth.
TEST(SensorModel, MeasuredSideslipIsTheTrueOneWithoutSensors) {
  const std::vector<std::string> set = {"duration=30", "controller.aftc.beta_source=measured"};
  for (const bool sensors : {false, true}) {
    SCOPED_TRACE(sensors ? "gnss-compass sensors" : "no sensor model");
    auto o = set;
    if (sensors) o.emplace_back("sensors.preset=gnss-compass");
    const Scenario s = load_scenario("paper/curve-weak", o);
    auto c = make_controller(s);
    const auto& aftc = dynamic_cast<const AftcController&>(*c);
    ClosedLoop loop(s.loop, s.truth, s.initial, *c);
    long periods = 0, equal = 0;
    double max_true_beta = 0.0;
    for (bool more = true; more; ++periods) {
      const VesselState truth = loop.state();
      more = loop.step();
      const double beta = std::atan2(truth.v, truth.u);
      max_true_beta = std::max(max_true_beta, std::abs(beta));
      equal += aftc.last_step().beta == beta;
    }
    ASSERT_EQ(periods, s.loop.periods() + 1);
    EXPECT_GT(max_true_beta, 0.01);  // a sideslip there is to see (rad)
    if (sensors) {
      EXPECT_LT(equal, periods / 100);  // noise: the controller's beta is not the truth's
    } else {
      EXPECT_EQ(equal, periods);  // every period, bit for bit
    }
  }
}

TEST(SensorNoiseInTheContext, TheControllerKnowsTheSensorsNoiseFiguresAndNothingWithoutSensors) {
  // What an onboard computer has from its sensors' datasheets: the presets' noise figures.
  const ControllerContext none = controller_context(load_scenario("paper/straight-weak", {}));
  EXPECT_FALSE(none.measurement_noise.any());
  const ControllerContext gnss =
      controller_context(load_scenario("paper/straight-weak", {"sensors.preset=gnss-compass"}));
  EXPECT_EQ(gnss.measurement_noise.position, 1.0);
  EXPECT_NEAR(gnss.measurement_noise.heading, 0.75 * kPi / 180.0, 1e-15);
  EXPECT_EQ(gnss.measurement_noise.velocity, 0.05);
  EXPECT_EQ(gnss.measurement_noise.yaw_rate, 0.005);
  const ControllerContext exact =
      controller_context(load_scenario("paper/straight-weak", {"sensors.preset=perfect"}));
  EXPECT_FALSE(exact.measurement_noise.any());  // channels on, each the truth
}
