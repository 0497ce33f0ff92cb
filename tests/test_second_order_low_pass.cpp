// The critically damped second-order low pass of robust AFTC's side-force filter
// (filter/second_order_low_pass.hpp): its samples against the continuous filter's step response,
// its start, and the lead y1 + T y1' that takes back a first-order lag T behind it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "coxswain/filter/second_order_low_pass.hpp"

using namespace coxswain;

TEST(SecondOrderLowPass, StepResponseIsTheContinuousFiltersAtEverySample) {
  // Zero-order hold discretization is exact for a held input: after a unit step at t = 0,
  // y1(t) = 1 - (1 + t / tau) exp(-t / tau) and y1'(t) = t / tau^2 exp(-t / tau) at t = n h.
  const double tau = 4.0, h = 0.01;
  SecondOrderLowPass f(tau, h);
  f.advance(0.0);  // at rest on 0
  double worst_value = 0.0, worst_rate = 0.0;
  for (int n = 1; n <= 4000; ++n) {
    f.advance(1.0);
    const double t = n * h, e = std::exp(-t / tau);
    worst_value = std::max(worst_value, std::abs(f.value() - (1.0 - (1.0 + t / tau) * e)));
    worst_rate = std::max(worst_rate, std::abs(f.rate() - t / (tau * tau) * e));
  }
  EXPECT_LT(worst_value, 1e-12);
  EXPECT_LT(worst_rate, 1e-12);
  EXPECT_GT(f.value(), 0.99);  // 40 s = 10 tau: 1 - 11 e^-10 = 0.9995
}

TEST(SecondOrderLowPass, StartsAtRestOnItsFirstInputAndHoldsAConstant) {
  SecondOrderLowPass f(2.0, 0.01);
  EXPECT_FALSE(f.state().started);
  f.advance(3.7);
  EXPECT_TRUE(f.state().started);
  EXPECT_EQ(f.value(), 3.7);
  EXPECT_EQ(f.rate(), 0.0);
  for (int n = 0; n < 1000; ++n) f.advance(3.7);
  EXPECT_NEAR(f.value(), 3.7, 1e-13);
  EXPECT_NEAR(f.rate(), 0.0, 1e-13);
}

TEST(SecondOrderLowPass, LeadTakesBackAFirstOrderLagBehindIt) {
  // A ramp through y1 + T y1' and then a first-order low pass of T (exact for a held input, and
  // read before it steps, as the sideslip filter of ialos.cpp) lags by the second-order filter's
  // 2 tau alone, not 2 tau + T; each filter's output read before its step adds one period.
  // Without the lead the lag is 2 tau + T (+ h).
  const double tau = 4.0, T = 40.0, h = 0.01;
  const double a = 1.0 - std::exp(-h / T);
  SecondOrderLowPass led(tau, h), plain(tau, h);
  double w_led = 0.0, w_plain = 0.0, out_led = 0.0, out_plain = 0.0;
  double t = 0.0;
  for (int n = 0; n <= 100000; ++n) {  // 1000 s: 25 T, every transient gone
    t = n * h;
    const double u_led = led.state().started ? led.value() + T * led.rate() : t;
    const double u_plain = plain.state().started ? plain.value() : t;
    out_led = n == 0 ? u_led : w_led;  // the first-order filter's output, read before its step
    out_plain = n == 0 ? u_plain : w_plain;
    w_led = n == 0 ? u_led : w_led + a * (u_led - w_led);
    w_plain = n == 0 ? u_plain : w_plain + a * (u_plain - w_plain);
    led.advance(t);
    plain.advance(t);
  }
  EXPECT_NEAR(t - out_led, 2.0 * tau + h, 0.1 * h);
  EXPECT_NEAR(t - out_plain, 2.0 * tau + T + h, 0.1 * h);
}

TEST(SecondOrderLowPass, RefusesATimeConstantOrStepThatIsNotAFinitePositiveNumber) {
  for (double x : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW((SecondOrderLowPass{x, 0.01}), std::invalid_argument) << x;
    EXPECT_THROW((SecondOrderLowPass{2.0, x}), std::invalid_argument) << x;
  }
}
