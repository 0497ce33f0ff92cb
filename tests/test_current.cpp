// Ocean currents (environment/current.hpp) in the 3-DOF models: the relative-velocity model of
// Fossen 2021 (eqs. 6.111-6.116, Property 10.1) against its analytic consequences, and the
// bounded, seeded Gauss-Markov variation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "coxswain/environment/current.hpp"
#include "coxswain/scenario/scenario.hpp"
#include "coxswain/sim/closed_loop.hpp"
#include "coxswain/sim/integrator.hpp"
#include "coxswain/vessel/vessel_presets.hpp"

using namespace coxswain;

namespace {

PlantTruth truth_of(const char* preset) {
  const VesselPreset p = *find_vessel_preset(preset);
  PlantTruth t;
  t.params = p.params;
  t.terms = p.terms;
  return t;
}

/// RK4 steps of h holding tau in the current c (no disturbance).
VesselState run(const PlantTruth& t, VesselState s, const Wrench& tau, const CurrentVelocity& c,
                int steps, double h) {
  auto none = [](int) { return BodyForce{}; };
  for (int k = 0; k < steps; ++k)
    s = integrate_plant_with(t, IntegratorMethod::rk4, 1, s, tau, h, none, c);
  return s;
}

}  // namespace

TEST(Current, VesselAtRestIsCarriedAlongWithTheSurgeTimeConstant) {
  // paper-usv at rest heading north in a 0.5 m/s current flowing north: v_r = r = 0 stay, and
  // u_r' = -(d11 / m11) u_r from u_r(0) = -0.5, so u(t) = 0.5 (1 - e^{-t/T}), T = m11 / d11, and
  // x(t) = 0.5 (t - T (1 - e^{-t/T})).
  const PlantTruth t = truth_of("paper-usv");
  const double T = 200.0 / 70.0, Vc = 0.5, time = 20.0;
  const VesselState s = run(t, {}, {}, {Vc, 0.0}, 2000, 0.01);
  EXPECT_NEAR(s.u, Vc * (1.0 - std::exp(-time / T)), 1e-10);
  EXPECT_NEAR(s.x, Vc * (time - T * (1.0 - std::exp(-time / T))), 1e-9);
  EXPECT_EQ(s.v, 0.0);
  EXPECT_EQ(s.r, 0.0);
  EXPECT_EQ(s.y, 0.0);
}

TEST(Current, ConstantCurrentIsAGalileanShiftOfTheStillWaterRun) {
  // Property 10.1 of Fossen 2021: in a constant irrotational current V the motion relative to
  // the water is that of still water. So from nu(0) = nu_r(0) + R^T V the run in the current is
  // the still-water run from nu_r(0), its positions shifted by V t and its body velocities by
  // R(psi)^T V, for the coupled, nonlinear CyberShip II under a turning input as for the
  // diagonal paper-usv.
  for (const char* preset : {"cybership2", "paper-usv"}) {
    const PlantTruth t = truth_of(preset);
    const bool small = std::string(preset) == "cybership2";
    const Wrench tau = small ? Wrench{1.5, 0.3} : Wrench{200.0, 50.0};
    const CurrentVelocity c{small ? 0.2 : 0.6, 2.0};  // towards 115 degrees
    const double vn = c.speed * std::cos(c.direction), ve = c.speed * std::sin(c.direction);
    const VesselState rel0{0.0, 0.0, 0.3, small ? 0.3 : 1.0, 0.02, 0.05};
    VesselState abs0 = rel0;
    abs0.u += vn * std::cos(rel0.psi) + ve * std::sin(rel0.psi);
    abs0.v += -vn * std::sin(rel0.psi) + ve * std::cos(rel0.psi);
    const int n = 6000;
    const double h = 0.005, time = n * h;
    const VesselState still = run(t, rel0, tau, {}, n, h);
    const VesselState moving = run(t, abs0, tau, c, n, h);
    EXPECT_GT(std::abs(still.psi - rel0.psi), 1.0) << preset;  // it turned
    EXPECT_NEAR(moving.psi, still.psi, 1e-9) << preset;
    EXPECT_NEAR(moving.r, still.r, 1e-9) << preset;
    EXPECT_NEAR(moving.x, still.x + vn * time, 1e-8) << preset;
    EXPECT_NEAR(moving.y, still.y + ve * time, 1e-8) << preset;
    const double cp = std::cos(still.psi), sp = std::sin(still.psi);
    EXPECT_NEAR(moving.u, still.u + vn * cp + ve * sp, 1e-9) << preset;
    EXPECT_NEAR(moving.v, still.v - vn * sp + ve * cp, 1e-9) << preset;
  }
}

TEST(Current, ZeroCurrentIsTheStillWaterModelBitForBit) {
  const PlantTruth t = truth_of("cybership2");
  const VesselState s0{1.0, -2.0, 0.4, 0.5, 0.05, -0.1};
  auto none = [](int) { return BodyForce{}; };
  const VesselState a =
      integrate_plant_with(t, IntegratorMethod::rk4, 3, s0, {1.0, 0.2}, 0.1, none);
  const VesselState b = integrate_plant_with(t, IntegratorMethod::rk4, 3, s0, {1.0, 0.2}, 0.1, none,
                                             CurrentVelocity{0.0, 1.0});
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
}

TEST(CurrentProcess, GaussMarkovIsSeededBoundedAndHasItsStatistics) {
  // T = 20 s, h = 0.1 s: a = e^{-0.005}. Stationary std 0.05 m/s and 10 deg, bounds +-3 sigma.
  CurrentSpec spec;
  spec.mean = {0.3, 1.0};
  spec.variation = {
      20.0, 0.05, 10.0 * std::numbers::pi / 180.0, 0.15, 0.45, 30.0 * std::numbers::pi / 180.0, 7};
  CurrentProcess p(spec, 0.1), q(spec, 0.1);
  CurrentSpec other = spec;
  other.variation.seed = 8;
  CurrentProcess o(other, 0.1);
  const int n = 400000;  // 40 000 s = 2000 correlation times
  double sum = 0.0, sum2 = 0.0, lag = 0.0, dsum2 = 0.0;
  std::vector<double> x(n);
  bool same = true, differs = false;
  for (int k = 0; k < n; ++k) {
    p.advance();
    q.advance();
    o.advance();
    same = same && p.now().speed == q.now().speed && p.now().direction == q.now().direction;
    differs = differs || p.now().speed != o.now().speed;
    ASSERT_GE(p.now().speed, 0.15);
    ASSERT_LE(p.now().speed, 0.45);
    ASSERT_LE(std::abs(p.now().direction - 1.0), 30.0 * std::numbers::pi / 180.0 + 1e-15);
    x[k] = p.now().speed - 0.3;
    sum += x[k];
    sum2 += x[k] * x[k];
    const double dd = p.now().direction - 1.0;
    dsum2 += dd * dd;
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(differs);
  // 2000 correlation times: the sample mean's std is about sigma sqrt(2T / time) = 0.0016.
  EXPECT_NEAR(sum / n, 0.0, 0.006);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.05, 0.005);
  EXPECT_NEAR(std::sqrt(dsum2 / n), 10.0 * std::numbers::pi / 180.0, 0.01);
  // autocorrelation at lag T: e^{-1} (clipping at 3 sigma changes it by far less)
  const int L = 200;
  for (int k = 0; k + L < n; ++k) lag += x[k] * x[k + L];
  EXPECT_NEAR(lag / (n - L) / (sum2 / n), std::exp(-1.0), 0.05);
}

TEST(CurrentProcess, ConstantCurrentNeverMoves) {
  CurrentSpec spec;
  spec.mean = {0.3, 0.5};
  CurrentProcess p(spec, 0.01);
  for (int k = 0; k < 100; ++k) p.advance();
  EXPECT_EQ(p.now().speed, 0.3);
  EXPECT_EQ(p.now().direction, 0.5);
}

TEST(CurrentClosedLoop, ScenarioCurrentIsRecordedAndMovesTheCraft) {
  // LOS-PID in a varying current from the scenario keys, on CyberShip II (3 DOF) and on the
  // Otter (6 DOF): the recorded current stays within its bounds and changes, and the plant feels
  // it (the still-water run ends elsewhere).
  for (const char* preset : {"cybership2", "otter"}) {
    const bool otter = std::string(preset) == "otter";
    const std::vector<std::string> base = {
        std::string("vessel.preset=") + preset, "controller.type=los-pid",
        otter ? "controller.u_d=1.5" : "controller.u_d=0.3", "duration=60"};
    std::vector<std::string> cur = base;
    for (const char* k : {"environment.current.speed=0.1", "environment.current.direction_deg=90",
                          "environment.current.variation.time_constant=10",
                          "environment.current.variation.speed_std=0.02",
                          "environment.current.variation.direction_std_deg=5",
                          "environment.current.variation.seed=3"})
      cur.emplace_back(k);
    const Scenario s = default_scenario(cur);
    EXPECT_EQ(s.truth.current.variation.speed_max, 0.1 + 3 * 0.02);
    auto c = make_controller(s);
    Recorder rec(record_columns(*c, nullptr, &s.loop, &s.truth), record_capacity(s.loop));
    const RunResult r = simulate(s.loop, s.truth, s.initial, *c, &rec);
    ASSERT_EQ(r.status, RunStatus::ok) << preset << ": " << r.reason;
    const std::size_t col = rec.column_index("current_speed");
    ASSERT_NE(col, Recorder::npos);
    const auto data = rec.data();
    double lo = 1.0, hi = 0.0;
    for (std::size_t k = 0; k < rec.rows(); ++k) {
      lo = std::min(lo, data[k * rec.columns() + col]);
      hi = std::max(hi, data[k * rec.columns() + col]);
    }
    EXPECT_GE(lo, 0.1 - 3 * 0.02) << preset;
    EXPECT_LE(hi, 0.1 + 3 * 0.02) << preset;
    EXPECT_GT(hi - lo, 0.005) << preset;
    const Scenario still = default_scenario(base);
    auto c2 = make_controller(still);
    const RunResult r2 = simulate(still.loop, still.truth, still.initial, *c2, nullptr);
    EXPECT_GT(std::hypot(r.final_state.x - r2.final_state.x, r.final_state.y - r2.final_state.y),
              0.05)
        << preset;
  }
}
