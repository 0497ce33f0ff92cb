// coxswain_bench: speed targets live here, never in unit tests (docs/performance.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "coxswain/experiment/campaign.hpp"
#include "coxswain/experiment/run.hpp"
#include "coxswain/scenario/scenario.hpp"
#include "coxswain/sim/closed_loop.hpp"

using namespace coxswain;

namespace {

Scenario paper_scenario(const char* name = "paper/straight-weak") {
  return load_scenario(name);
}

/// Plant RK4 steps of a scenario's truth from x under a constant input.
void plant_steps(benchmark::State& st, const Scenario& s, VesselState x, const Wrench& tau) {
  double t = 0.0;
  for (auto _ : st) {
    x = integrate_plant(s.truth, IntegratorMethod::rk4, 1, t, x, tau, 0.01);
    t += 0.01;
    benchmark::DoNotOptimize(x);
  }
}
void BM_PlantRk4Step(benchmark::State& st) {
  plant_steps(st, paper_scenario(), {0, 10, 0.3, 1.0, 0.1, 0.05}, {80.0, 5.0});
}
BENCHMARK(BM_PlantRk4Step);
/// The general 3-DOF model with every CyberShip II term (coupled inertia, nonlinear damping).
void BM_PlantRk4StepCyberShip2(benchmark::State& st) {
  plant_steps(st, default_scenario({"vessel.preset=cybership2"}), {0, 10, 0.3, 0.3, 0.02, 0.05},
              {1.0, 0.1});
}
BENCHMARK(BM_PlantRk4StepCyberShip2);

/// A plant period of the WAM-V (one RK4 step of the general 3-DOF model, the disturbance
/// evaluated exactly), without weather and with the `fresh` weather: the wind's load and the
/// waves' drift evaluated at the period's start and held, the wind's gusts and the sea's phasors
/// advanced every refresh (what ClosedLoop does per period on the plant's side; the first-order
/// motion the sensors see is not part of the plant). The target: weather within 1.5 times calm.
void plant_period_weather(benchmark::State& st, const Scenario& s) {
  VesselState x{0, 10, 0.3, 1.5, 0.05, 0.02};
  const Wrench tau{240.0, 20.0};
  const double h = s.loop.control_period;
  WeatherAtVessel w;
  const bool on = s.truth.wind.active() || s.truth.waves.active();
  if (on) w = WeatherAtVessel(s.truth.wind, s.truth.wind_load, s.truth.waves, s.truth.hull, h, x);
  long k = 0;
  double t = 0.0;
  for (auto _ : st) {
    BodyForce env{};
    if (on) {
      w.update(k, x);
      const BodyForce& a = w.wind_load();
      const BodyForce& b = w.drift();
      env = {a.u + b.u, a.v + b.v, a.r + b.r};
    }
    int step = 0;
    auto source = [&](int kind) {
      double tt = t;
      if (kind == 1) tt = t + (step + 0.5) * h;
      if (kind == 2) tt = t + (++step) * h;
      BodyForce d = s.truth.disturbance(tt);
      if (on) {
        d.u += env.u;
        d.v += env.v;
        d.r += env.r;
      }
      return d;
    };
    x = integrate_plant_with(s.truth, IntegratorMethod::rk4, 1, x, tau, h, source);
    t += h;
    ++k;
    benchmark::DoNotOptimize(x);
  }
}
void BM_PlantPeriodWamv(benchmark::State& st) {
  plant_period_weather(st, default_scenario({"vessel.preset=wam-v"}));
}
BENCHMARK(BM_PlantPeriodWamv);
void BM_PlantPeriodWamvWeather(benchmark::State& st) {
  plant_period_weather(st, default_scenario({"vessel.preset=wam-v", "environment.weather=fresh",
                                             "environment.wind.direction_deg=30"}));
}
BENCHMARK(BM_PlantPeriodWamvWeather);

/// One RK4 step of the 6-DOF Otter (propeller dynamics included), turning.
void BM_OtterRk4Step(benchmark::State& st) {
  const OtterModel m = make_otter_model({});
  OtterState x;
  x.nu[0] = 1.5;
  x.n[0] = 90.0;
  x.n[1] = 60.0;
  const double n[2] = {90.0, 60.0};
  for (auto _ : st) {
    x = otter_rk4_step(m, x, n, {}, 0.01);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_OtterRk4Step);

/// One controller update on measurements that move like a real run's.
void controller_update(benchmark::State& st, const char* type) {
  const Scenario s = paper_scenario();
  auto c = make_controller(s, type);
  Measurement m{0, 0, 10, 0, 1.0, 0.0, 0.0};
  c->reset(m);
  long k = 0;
  for (auto _ : st) {
    m.t = k * 0.01;
    m.x += 0.007;
    m.y += 0.007;
    m.psi = 0.78 + 0.01 * ((k & 15) - 8);
    benchmark::DoNotOptimize(c->update(m));
    ++k;
  }
}
void BM_UpdateLosPid(benchmark::State& st) {
  controller_update(st, "los-pid");
}
void BM_UpdateAftc(benchmark::State& st) {
  controller_update(st, "aftc");
}
void BM_UpdateAnnc(benchmark::State& st) {
  controller_update(st, "annc");
}
BENCHMARK(BM_UpdateLosPid);
BENCHMARK(BM_UpdateAftc);
BENCHMARK(BM_UpdateAnnc);

/// One closed-loop control period: AFTC update, saturation, one RK4 substep, recording every 10th
/// period (the shipped scenario's decimation). The loop restarts when the 200 s run ends.
void closed_loop_period(benchmark::State& st, const Scenario& s, const char* type = "aftc") {
  auto c = make_controller(s, type);
  Recorder rec(record_columns(*c, nullptr, &s.loop, &s.truth), record_capacity(s.loop));
  auto loop = std::make_unique<ClosedLoop>(s.loop, s.truth, s.initial, *c, &rec);
  for (auto _ : st) {
    if (!loop->step()) {
      st.PauseTiming();
      rec = Recorder(record_columns(*c, nullptr, &s.loop, &s.truth), record_capacity(s.loop));
      loop = std::make_unique<ClosedLoop>(s.loop, s.truth, s.initial, *c, &rec);
      st.ResumeTiming();
    }
  }
}
void BM_ClosedLoopPeriodAftc(benchmark::State& st) {
  closed_loop_period(st, paper_scenario());
}
BENCHMARK(BM_ClosedLoopPeriodAftc);
/// The same with the gnss-compass sensor set (docs/model.md): noise, latency, dropouts.
void BM_ClosedLoopPeriodAftcSensors(benchmark::State& st) {
  closed_loop_period(st, load_scenario("paper/straight-weak", {"sensors.preset=gnss-compass"}));
}
BENCHMARK(BM_ClosedLoopPeriodAftcSensors);

/// LOS-PID on the 6-DOF Otter: update, allocation, one Otter RK4 step, recording every period.
void BM_ClosedLoopPeriodLosPidOtter(benchmark::State& st) {
  closed_loop_period(st,
                     default_scenario({"vessel.preset=otter", "controller.u_d=1.5",
                                       "initial_state.y=10", "initial_state.u=1.5"}),
                     "los-pid");
}
BENCHMARK(BM_ClosedLoopPeriodLosPidOtter);

/// LOS-PID on the WAM-V, calm and in the `fresh` weather (wind, gusts, waves: the drift in the
/// plant, the first-order motion in what the controller sees).
void BM_ClosedLoopPeriodLosPidWamv(benchmark::State& st) {
  closed_loop_period(st,
                     default_scenario({"vessel.preset=wam-v", "controller.u_d=1.5",
                                       "initial_state.y=10", "initial_state.u=1.5"}),
                     "los-pid");
}
BENCHMARK(BM_ClosedLoopPeriodLosPidWamv);
void BM_ClosedLoopPeriodLosPidWamvWeather(benchmark::State& st) {
  closed_loop_period(
      st,
      default_scenario({"vessel.preset=wam-v", "controller.u_d=1.5", "initial_state.y=10",
                        "initial_state.u=1.5", "environment.weather=fresh"}),
      "los-pid");
}
BENCHMARK(BM_ClosedLoopPeriodLosPidWamvWeather);

/// The measurement model alone: one period of the gnss-compass set (four channels).
void BM_SensorMeasure(benchmark::State& st) {
  SensorModel m(find_sensor_preset("gnss-compass")->config, 0.01);
  VesselState x{0, 10, 0.3, 1.0, 0.1, 0.05};
  m.start(x);
  long k = 0;
  for (auto _ : st) {
    x.x += 0.01;
    benchmark::DoNotOptimize(m.measure(k, k * 0.01, x));
    ++k;
  }
}
BENCHMARK(BM_SensorMeasure);

/// One period of the navigation filter on the gnss-compass set (docs/navigation.md): the gyro's
/// sample every period, the heading's every 10th, GNSS and velocity every 20th, each fused at its
/// 0.1 s latency on the delayed horizon, and the output predictor to now.
void BM_NavigationFilterPeriod(benchmark::State& st) {
  const Scenario s = load_scenario("paper/straight-weak", {"sensors.preset=gnss-compass"});
  NavigationFilter f(s.loop.navigation);
  f.reset(Measurement{0.0, 0.0, 10.0, 0.3, 1.0, 0.0, 0.0});
  long k = 0;
  for (auto _ : st) {
    ++k;
    const double t = 0.01 * (k - 10);  // the time the samples arriving now were taken
    if (k % 20 == 0) {
      f.add(NavigationChannel::gnss, k - 10, t * 0.955, 10.0 + t * 0.296);
      f.add(NavigationChannel::velocity, k - 10, 1.0, 0.0);
    }
    if (k % 10 == 0) f.add(NavigationChannel::heading, k - 10, 0.3);
    f.add(NavigationChannel::yaw_rate, k, 0.0);
    benchmark::DoNotOptimize(f.step(Wrench{70.0, 0.0}));
  }
}
BENCHMARK(BM_NavigationFilterPeriod);

/// A whole 200 s paper scenario at h = 0.01 s (20,001 periods, RK4, recording every 10th).
void whole_scenario(benchmark::State& st, const char* type) {
  const Scenario s = paper_scenario();
  for (auto _ : st) {
    RunArtifacts r = run_scenario(s, type);
    benchmark::DoNotOptimize(r.result.metrics.iea_ye);
  }
  st.counters["periods"] = static_cast<double>(s.loop.periods() + 1);
  st.counters["ns_per_period"] = benchmark::Counter(
      static_cast<double>(s.loop.periods() + 1),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_Scenario200sLosPid(benchmark::State& st) {
  whole_scenario(st, "los-pid");
}
void BM_Scenario200sAftc(benchmark::State& st) {
  whole_scenario(st, "aftc");
}
void BM_Scenario200sAnnc(benchmark::State& st) {
  whole_scenario(st, "annc");
}
BENCHMARK(BM_Scenario200sLosPid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Scenario200sAftc)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Scenario200sAnnc)->Unit(benchmark::kMillisecond);

/// A 1,000-run Monte Carlo campaign of the 200 s straight-weak case (initial offset and yaw
/// deviation sampled), on the given number of threads, without output files.
void BM_Campaign1000(benchmark::State& st) {
  const auto file = std::filesystem::temp_directory_path() / "coxswain_bench_campaign.yaml";
  std::ofstream(file) << shipped_scenario_text("paper/straight-weak")
                      << "campaign:\n  vary:\n    initial_state.y: {uniform: [-10, 10]}\n"
                         "    vessel.deviation.k_r: {uniform: [0.0, 0.2]}\n";
  CampaignOptions opt;
  opt.scenario = file.string();
  opt.runs = 1000;
  opt.seed = 1;
  opt.threads = static_cast<int>(st.range(0));
  for (auto _ : st) {
    const CampaignResult r = run_campaign(opt);
    benchmark::DoNotOptimize(r.counts);
  }
}
BENCHMARK(BM_Campaign1000)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
