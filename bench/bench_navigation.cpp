// The navigation filter's and the sensor model's cost per control period (docs/performance.md):
// the EKF's prediction and its corrections, one period of the whole filter with every channel
// fresh (the motion-capture preset: every channel at the control rate) and the sensor model's
// noise draws. Each benchmark feeds a turning vessel's states, so that the Jacobian and the
// covariance are those of a run, not of a fixed point.
#include <benchmark/benchmark.h>

#include <cmath>

#include "coxswain/core/random.hpp"
#include "coxswain/navigation/ekf.hpp"
#include "coxswain/navigation/navigation_filter.hpp"
#include "coxswain/sensor/sensor_model.hpp"

using namespace coxswain;

namespace {

constexpr double kH = 0.01;

/// The filter's default for the preset on the paper's vessel (every 3-DOF preset: the nominal
/// model with the unmodelled accelerations; the biases as the preset has them).
NavigationSettings settings_for(const char* preset) {
  const SensorConfig c = find_sensor_preset(preset)->config;
  return resolve_navigation(NavigationParams{}, c, VesselParams{}, ActuatorLimits{}, kH);
}

/// A slow turn at 1.5 m/s: the state at period k.
VesselState turning(long k) {
  const double t = static_cast<double>(k) * kH;
  return {1.5 * t, 0.2 * std::sin(0.1 * t), 0.3 + 0.05 * std::sin(0.2 * t), 1.5,
          0.1,     0.01 * std::cos(0.2 * t)};
}

Measurement as_fix(const VesselState& s) {
  return {0.0, s.x, s.y, s.psi, s.u, s.v, s.r};
}

/// One prediction (P = F P F' + Q) of the nominal model, every state on.
void BM_NavigationEkfPredict(benchmark::State& st) {
  NavigationSettings s = settings_for("gnss-compass");
  s.gyro_bias = s.gnss_bias = true;
  s.gyro_bias_sd = s.gnss_bias_sd = 0.1;
  NavigationEkf ekf(s);
  ekf.reset(as_fix(turning(0)));
  const Wrench tau{40.0, 5.0};
  for (auto _ : st) benchmark::DoNotOptimize(ekf.predict(tau));
}
BENCHMARK(BM_NavigationEkfPredict);

/// A heading correction (one component) and a GNSS correction (two, with the GNSS bias), each
/// after a prediction, with the innovation the truth's, so that every sample is fused.
void BM_NavigationEkfPredictAndFuse(benchmark::State& st) {
  NavigationSettings s = settings_for("gnss-compass");
  s.gnss_bias = true;
  s.gnss_bias_sd = 0.1;
  NavigationEkf ekf(s);
  ekf.reset(as_fix(turning(0)));
  const Wrench tau{40.0, 5.0};
  long k = 0;
  for (auto _ : st) {
    const VesselState truth = turning(++k);
    ekf.predict(tau);
    benchmark::DoNotOptimize(ekf.fuse_heading(truth.psi));
    benchmark::DoNotOptimize(ekf.fuse_gnss(truth.x, truth.y));
    if (k == 100000) {
      k = 0;
      ekf.reset(as_fix(turning(0)));
    }
  }
}
BENCHMARK(BM_NavigationEkfPredictAndFuse);

/// One control period of the sensor model and the navigation filter with the motion-capture
/// preset: four noisy samples, a prediction, four corrections and the output predictor.
void BM_SensorsAndFilterMotionCapturePeriod(benchmark::State& st) {
  const SensorConfig c = find_sensor_preset("motion-capture")->config;
  SensorConfig cfg = c;
  cfg.enabled = true;
  NavigationFilter filter(settings_for("motion-capture"));
  SensorModel sensors(cfg, kH);
  filter.reset(sensors.start(turning(0)));
  const Wrench tau{40.0, 5.0};
  long k = 0;
  for (auto _ : st) {
    ++k;
    const VesselState truth = turning(k);
    sensors.measure(k, static_cast<double>(k) * kH, truth);
    const SensorChannel* ch[] = {&sensors.gnss(), &sensors.heading(), &sensors.velocity(),
                                 &sensors.yaw_rate()};
    for (int i = 0; i < kNavigationChannels; ++i)
      if (sensors.fresh(i))
        filter.add(static_cast<NavigationChannel>(i), ch[i]->held_period(), ch[i]->held()[0],
                   ch[i]->held()[1]);
    benchmark::DoNotOptimize(filter.step(tau));
  }
}
BENCHMARK(BM_SensorsAndFilterMotionCapturePeriod);

/// One standard normal draw of the sensors' noise.
void BM_SampleNormal(benchmark::State& st) {
  Rng rng(12345);
  for (auto _ : st) benchmark::DoNotOptimize(sample_normal(rng, 0.0, 1.0));
}
BENCHMARK(BM_SampleNormal);

}  // namespace
