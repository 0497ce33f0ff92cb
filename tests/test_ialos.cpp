// IALOS guidance, eqs. (7)-(19).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coxswain/core/math.hpp"
#include "coxswain/guidance/ialos.hpp"

using namespace coxswain;

namespace {

constexpr double kH = 0.01;

/// Tolerance for "on the path": rounding of coordinates of size |p| (m).
double tol(const PathPoint& p) {
  return 1e-12 * (1.0 + std::abs(p.x) + std::abs(p.y));
}

void check_on_path(const Path& path, double theta, double U) {
  const PathPoint p = evaluate(path, theta);
  const double gamma_p = std::atan2(p.dy, p.dx);
  Ialos g(path, IalosParams{});
  g.reset(theta, 0.0, gamma_p);
  const Measurement m{0.0, p.x, p.y, gamma_p, U, 0.0, 0.0};  // path heading, zero sideslip
  const IalosOutput o = g.evaluate(m);
  EXPECT_NEAR(o.x_e, 0.0, tol(p)) << theta;
  EXPECT_NEAR(o.y_e, 0.0, tol(p)) << theta;
  EXPECT_NEAR(wrap_to_pi(o.psi_d - gamma_p), 0.0, 1e-12) << theta;  // eq. (17): psi_d = gamma_p
  EXPECT_NEAR(o.theta_dot, U / std::hypot(p.dx, p.dy), 1e-12 * (1.0 + U)) << theta;  // eq. (19)
  EXPECT_NEAR(o.beta_hat_dot, 0.0, 1e-12);                                           // eq. (18)
  EXPECT_GT(o.psi_d, -kPi);
  EXPECT_LE(o.psi_d, kPi);
}

}  // namespace

TEST(IalosOnPath, StraightLine) {
  for (double heading : {0.0, 0.785, -2.0, kPi})
    for (double theta : {-50.0, 0.0, 13.0, 400.0})
      check_on_path(StraightLine{3.0, -7.0, heading}, theta, 1.3);
}

TEST(IalosOnPath, PaperSineCurve) {
  const Path path = SineCurve{20.0, 20.0, 0.0, 0.0};  // p = [20 sin(theta/20) + theta, theta]
  for (double theta = -100.0; theta <= 300.0; theta += 7.3) check_on_path(path, theta, 1.0);
}

TEST(IalosOnPath, Circle) {
  for (bool cw : {true, false}) {
    const Path path = CirclePath{10.0, -5.0, 50.0, 0.3, cw};
    for (double theta = 0.0; theta <= 2.0 * kPi * 50.0 * 1.5; theta += 11.0)
      check_on_path(path, theta, 0.8);
  }
}

TEST(IalosEuler, OutputsFromStartStatesThenForwardEuler) {
  Ialos g(StraightLine{0.0, 0.0, 0.5}, IalosParams{});
  g.reset(10.0, 0.05, 0.0);
  const Measurement m{0.0, 12.0, 9.0, 0.2, 1.1, 0.1, 0.0};
  const IalosOutput o = g.step(m, kH);
  EXPECT_EQ(o.theta, 10.0);
  EXPECT_EQ(o.beta_hat, 0.05);
  EXPECT_DOUBLE_EQ(g.state().theta, 10.0 + kH * o.theta_dot);
  EXPECT_DOUBLE_EQ(g.state().beta_hat, 0.05 + kH * o.beta_hat_dot);
  EXPECT_EQ(g.state().psi_d_unwrapped, o.psi_d_unwrapped);
  // eq. (18) by hand
  const double norm = std::hypot(10.0, o.y_e + 10.0 * 0.05);
  EXPECT_NEAR(o.beta_hat_dot, 6.0 * (o.U * o.y_e * 10.0 / norm - 0.05), 1e-12);
  // eq. (17): a vessel to the right of the path (y_e > 0) is steered left of gamma_p.
  Ialos g2(StraightLine{}, IalosParams{});
  g2.reset(0.0, 0.0, 0.0);
  const IalosOutput right = g2.evaluate(Measurement{0.0, 0.0, 5.0, 0.0, 1.0, 0.0, 0.0});
  EXPECT_NEAR(right.psi_d, -std::atan(0.5), 1e-15);
}

TEST(IalosUnwrap, ContinuousAcrossPi) {
  // A vessel driven exactly along a circle: gamma_p sweeps through +-pi twice per lap.
  const Path path = CirclePath{0.0, 0.0, 30.0, 0.0, true};
  Ialos g(path, IalosParams{});
  double theta = 0.0;
  const PathPoint p0 = evaluate(path, 0.0);
  g.reset(0.0, 0.0, std::atan2(p0.dy, p0.dx));
  double prev = g.state().psi_d_unwrapped;
  int wraps = 0;
  double prev_wrapped = 0.0;
  for (int k = 0; k < 40000; ++k) {
    const PathPoint p = evaluate(path, theta);
    const double psi = std::atan2(p.dy, p.dx);
    const IalosOutput o = g.step(Measurement{k * kH, p.x, p.y, psi, 1.0, 0.0, 0.0}, kH);
    ASSERT_LT(std::abs(o.psi_d_unwrapped - prev), 0.1) << k;
    ASSERT_NEAR(wrap_to_pi(o.psi_d_unwrapped - o.psi_d), 0.0, 1e-9);
    if (k > 0 && std::abs(o.psi_d - prev_wrapped) > kPi) ++wraps;
    prev = o.psi_d_unwrapped;
    prev_wrapped = o.psi_d;
    theta = g.state().theta;
  }
  EXPECT_GE(wraps, 1);                   // the wrapped psi_d did jump...
  EXPECT_GT(std::abs(prev), 2.0 * kPi);  // ...while the unwrapped one kept turning
}

TEST(IalosFinite, RandomAndExtremeInputs) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Path paths[] = {StraightLine{0.0, 0.0, 0.3}, SineCurve{}, CirclePath{},
                        PolylinePath({{0, 0}, {100, 0}, {100, 100}}, 10.0)};
  const double scales[] = {1.0, 1e3, 1e6, 1e9};
  for (const Path& path : paths)
    for (int trial = 0; trial < 500; ++trial) {
      const double scale = scales[trial % 4];
      Ialos g(path, IalosParams{});
      g.reset(scale * uni(rng), 1.5 * uni(rng), 10.0 * uni(rng));
      for (int k = 0; k < 20; ++k) {
        const bool at_rest = trial % 5 == 0;  // U = 0
        const Measurement m{k * kH,
                            scale * uni(rng),
                            scale * uni(rng),
                            kPi * uni(rng),
                            at_rest ? 0.0 : 5.0 * uni(rng),
                            at_rest ? 0.0 : 2.0 * uni(rng),
                            uni(rng)};
        const IalosOutput o = g.step(m, kH);
        for (double x :
             {o.gamma_p, o.gamma_p_dot, o.x_e, o.y_e, o.psi_d, o.psi_d_unwrapped, o.theta_dot,
              o.beta_hat_dot, o.U, o.los_norm, g.state().theta, g.state().beta_hat})
          ASSERT_TRUE(std::isfinite(x)) << path_type_name(path) << " trial " << trial;
        ASSERT_GT(o.psi_d, -kPi);
        ASSERT_LE(o.psi_d, kPi);
        if (at_rest) {
          ASSERT_EQ(o.U, 0.0);
        }
      }
    }
}

TEST(IalosParams, RejectNonPositive) {
  EXPECT_THROW(Ialos(StraightLine{}, IalosParams{0.0, 6.0, 10.0}), std::invalid_argument);
  EXPECT_THROW(Ialos(StraightLine{}, IalosParams{10.0, -1.0, 10.0}), std::invalid_argument);
  EXPECT_THROW(Ialos(StraightLine{}, IalosParams{10.0, 6.0, NAN}), std::invalid_argument);
}
