#pragma once
#include <cmath>
#include <numbers>

namespace coxswain {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Wraps an angle to (-pi, pi].
inline double wrap_to_pi(double a) {
  if (a > -kPi && a <= kPi) return a;  // fast path: no fmod in the common case
  a = std::fmod(a + kPi, kTwoPi);
  if (a <= 0.0) a += kTwoPi;
  return a - kPi;
}

/// Returns the angle equal to `a` modulo 2*pi that lies closest to `reference`:
/// removes the 2*pi jumps of an angle sequence (errata: unwrap psi_d before the TD).
inline double unwrap_near(double a, double reference) {
  return reference + wrap_to_pi(a - reference);
}

/// cos and sin of (a + delta) from c = cos a, s = sin a. For |delta| < 0.02 rad (a yaw rate below
/// 4 rad/s over half a 0.01 s step) by angle addition with the Taylor series of cos delta and
/// sin delta, whose first omitted terms (delta^8/8!, delta^9/9!) lie below 1e-18: equal to the
/// library's result to rounding, at a fraction of its cost. Otherwise the library's.
inline void cos_sin_shifted(double c, double s, double delta, double angle, double& c_out,
                            double& s_out) {
  if (std::abs(delta) < 0.02) {
    const double d2 = delta * delta;
    const double cd = 1.0 - 0.5 * d2 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
    const double sd = delta * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
    c_out = c * cd - s * sd;
    s_out = s * cd + c * sd;
  } else {
    c_out = std::cos(angle);
    s_out = std::sin(angle);
  }
}

/// sign(x) with sign(0) = 0, as used in eqs. (28)-(29), (53).
inline double sign(double x) {
  return static_cast<double>((x > 0.0) - (x < 0.0));
}

/// |x|^p sign(x), element of eq. (28). exp(p log|x|) rather than pow(): the same value to a few
/// ulps at half the cost (it sits in the observer's inner step, three times per period).
inline double sig_pow(double x, double p) {
  const double a = std::abs(x);
  if (!(a > 0.0)) return a == 0.0 ? 0.0 : x;  // 0 stays 0; NaN propagates to the caller's guard
  if (std::isinf(a)) return x;
  const double e = std::exp(p * std::log(a));
  return x < 0.0 ? -e : e;  // sign(x) e
}

/// sqrt(a^2 + b^2) without std::hypot's cost where no overflow is possible; std::hypot beyond.
inline double norm2(double a, double b) {
  constexpr double kSafe = 1e150;  // a^2 + b^2 stays finite below this
  if (std::abs(a) < kSafe && std::abs(b) < kSafe) return std::sqrt(a * a + b * b);
  return std::hypot(a, b);
}

/// True when every argument is finite, without a branch per value. A finite sum s (s - s == 0)
/// needs every term finite: one addition a value. Only when the sum is not finite (an infinite
/// or NaN term, or finite terms whose sum overflows) is each term tested: x * 0 is (+-)0 for a
/// finite x and NaN for an infinite or NaN one.
template <class... T>
inline bool all_finite(T... x) {
  const double sum = (x + ...);
  return sum - sum == 0.0 || ((x * 0.0) + ...) == 0.0;
}

inline double clamp(double x, double lo, double hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

inline double square(double x) {
  return x * x;
}

/// (1 - cos x)/x, finite at 0 (removable singularity, errata on eq. (24)).
inline double one_minus_cos_over_x(double x) {
  if (std::abs(x) < 1e-4) return x * (0.5 - x * x / 24.0);
  return (1.0 - std::cos(x)) / x;
}

/// sin(x)/x, finite at 0.
inline double sinc(double x) {
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

/// The same two with cos x and sin x already at hand: the same doubles.
inline double one_minus_cos_over_x(double x, double cos_x) {
  if (std::abs(x) < 1e-4) return x * (0.5 - x * x / 24.0);
  return (1.0 - cos_x) / x;
}
inline double sinc(double x, double sin_x) {
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return sin_x / x;
}

}  // namespace coxswain
