// controller.type: open-loop (control/open_loop.hpp) against the analytic responses of the
// diagonal paper-usv (eq. 4: with v = r = 0, m11 u' = -d11 u + tau_u; with u = v = 0,
// m33 r' = -d33 r + tau_r) and, for the Otter, the scheduled shaft speeds.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "coxswain/scenario/scenario.hpp"
#include "coxswain/sim/closed_loop.hpp"

using namespace coxswain;

namespace {

constexpr double kM11 = 200.0, kD11 = 70.0, kM33 = 80.0, kD33 = 50.0;  // paper-usv

struct OpenRun {
  RunResult result;
  Scenario scenario;
};

OpenRun run(std::vector<std::string> overrides) {
  overrides.insert(overrides.begin(), {"vessel.preset=paper-usv", "controller.type=open-loop",
                                       "environment.disturbance.preset=none", "initial_state.u=0"});
  OpenRun r{{}, default_scenario(overrides)};
  auto c = make_controller(r.scenario);
  r.result = simulate(r.scenario.loop, r.scenario.truth, r.scenario.initial, *c, nullptr);
  return r;
}

}  // namespace

TEST(OpenLoop, ConstantSurgeForceReachesTheSteadySurgeOfItsDamping) {
  // tau_u = 140 N from rest: u(t) = (tau_u / d11)(1 - e^{-d11 t / m11}), u -> 2 m/s.
  const OpenRun r = run({"controller.open_loop.tau_u={constant: 140}", "duration=40"});
  ASSERT_EQ(r.result.status, RunStatus::ok) << r.result.reason;
  const double t = r.result.t_end;  // the state at the last period's start
  EXPECT_NEAR(r.result.final_state.u, 140.0 / kD11 * (1.0 - std::exp(-kD11 * t / kM11)), 1e-9);
  EXPECT_NEAR(r.result.final_state.u, 2.0, 1e-5);
  EXPECT_EQ(r.result.final_state.r, 0.0);
  EXPECT_EQ(r.result.final_state.v, 0.0);
}

TEST(OpenLoop, StepsSwitchAtTheirTimes) {
  // tau_u: +70 N at 5 s, -70 N at 15 s: u = 1 - e^{-(t - 5)/T} on [5, 15], then decays with T.
  const double T = kM11 / kD11;
  const OpenRun on =
      run({"controller.open_loop.tau_u={steps: [[5, 70], [15, -70]]}", "duration=15"});
  EXPECT_NEAR(on.result.final_state.u, 1.0 - std::exp(-10.0 / T), 1e-9);
  const OpenRun before = run({"controller.open_loop.tau_u={steps: [[5, 70]]}", "duration=5"});
  EXPECT_EQ(before.result.final_state.u, 0.0);  // the step is applied from t = 5 s on
  const OpenRun off =
      run({"controller.open_loop.tau_u={steps: [[5, 70], [15, -70]]}", "duration=25"});
  EXPECT_NEAR(off.result.final_state.u, (1.0 - std::exp(-10.0 / T)) * std::exp(-10.0 / T), 1e-9);
}

TEST(OpenLoop, SinusoidalYawMomentGivesTheFirstOrderResponse) {
  // tau_r = A sin(w t) on the yaw axis alone: r(t) = A / (d33^2 + m33^2 w^2) *
  // (d33 sin wt - m33 w cos wt + m33 w e^{-d33 t / m33}). The input is held over each period
  // (h = 1 ms here): a delay of h/2, so the match is to about A w h / (2 d33).
  const double A = 20.0, w = 0.5;
  const OpenRun r = run({"controller.open_loop.tau_r={terms: [{amplitude: 20, omega: 0.5}]}",
                         "duration=21", "control_period=0.001"});
  const double t = r.result.t_end, den = kD33 * kD33 + kM33 * kM33 * w * w;
  const double expected =
      A / den *
      (kD33 * std::sin(w * t) - kM33 * w * std::cos(w * t) + kM33 * w * std::exp(-kD33 * t / kM33));
  EXPECT_NEAR(r.result.final_state.r, expected, 2e-4);
  EXPECT_GT(std::abs(expected), 0.1);
  EXPECT_EQ(r.result.final_state.u, 0.0);
}

TEST(OpenLoop, OtterShaftSpeedsAreTheScheduledOnesAndMirror) {
  // n1, n2 scheduled: the allocation's commands are those speeds (the round trip through the
  // thrust wrench, to rounding), and swapping them mirrors the motion.
  auto otter = [](const char* n1, const char* n2) {
    return default_scenario({"vessel.preset=otter", "controller.type=open-loop",
                             std::string("controller.open_loop.n1={constant: ") + n1 + "}",
                             std::string("controller.open_loop.n2={constant: ") + n2 + "}",
                             "initial_state.u=0", "duration=30"});
  };
  const Scenario s = otter("60", "90"), m = otter("90", "60");
  auto c = make_controller(s), cm = make_controller(m);
  Recorder rec(record_columns(*c, nullptr, &s.loop, &s.truth), record_capacity(s.loop));
  const RunResult a = simulate(s.loop, s.truth, s.initial, *c, &rec);
  const RunResult b = simulate(m.loop, m.truth, m.initial, *cm, nullptr);
  ASSERT_EQ(a.status, RunStatus::ok) << a.reason;
  const auto data = rec.data();
  const std::size_t n1c = rec.column_index("n1_cmd"), n2c = rec.column_index("n2_cmd");
  const std::size_t n1 = rec.column_index("n1");
  for (std::size_t k = 1; k < rec.rows(); ++k) {
    ASSERT_NEAR(data[k * rec.columns() + n1c], 60.0, 1e-9) << k;
    ASSERT_NEAR(data[k * rec.columns() + n2c], 90.0, 1e-9) << k;
  }
  EXPECT_NEAR(data[(rec.rows() - 1) * rec.columns() + n1], 60.0, 1e-6);  // the lag settled
  EXPECT_GT(std::abs(a.final_state.r), 0.05) << a.final_state.r;         // it turns
  EXPECT_NEAR(b.final_state.x, a.final_state.x, 1e-9);
  EXPECT_NEAR(b.final_state.y, -a.final_state.y, 1e-9);
  EXPECT_NEAR(b.final_state.psi, -a.final_state.psi, 1e-9);
  EXPECT_NEAR(b.final_state.r, -a.final_state.r, 1e-9);
}
