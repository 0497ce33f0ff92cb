// Portable random numbers (include/coxswain/core/random.hpp). Compiled with -ffp-contract=off
// (CMakeLists.txt) so that no a * b + c becomes a fused multiply-add.
#include "coxswain/core/random.hpp"

#include <bit>
#include <cmath>
#include <limits>

#if defined(__clang__)
#pragma clang fp contract(off)
#endif

namespace coxswain {

std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t splitmix64_mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Rng::Rng(std::uint64_t key) {
  std::uint64_t z = key;
  for (auto& w : s_) {
    w = splitmix64_mix(z);
    z += 0x9e3779b97f4a7c15ULL;
  }
}

namespace {
inline std::uint64_t rotl(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}
}  // namespace

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform01() {
  return static_cast<double>(next() >> 11) * 0x1.0p-53;
}

double sample_uniform(Rng& rng, double a, double b) {
  const double u = rng.uniform01();
  const double width = b - a;
  const double scaled = width * u;
  const double v = a + scaled;
  return v > b ? b : v;  // a rounding up to b is the only way out of [a, b)
}

namespace {

/// portable_log() of a finite x > 0.
double log_positive(double x) {
  // x = m 2^e, m in [0.5, 1), exactly as std::frexp has it: from the bits of a normal x (its
  // exponent field and its significand under the exponent of 0.5), by frexp for a subnormal one.
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  const int field = static_cast<int>(bits >> 52) & 0x7ff;
  int e = field - 1022;
  double m = 0.0;
  if (field != 0)
    m = std::bit_cast<double>((bits & 0x000fffffffffffffULL) | 0x3fe0000000000000ULL);
  else
    m = std::frexp(x, &e);
  if (m < 0.70710678118654752440) {
    m = m * 2.0;  // exact
    e -= 1;
  }
  // m in [sqrt(1/2), sqrt(2)). With f = m - 1 (exact, Sterbenz) and s = f / (2 + f),
  // log m = 2 atanh(s) = f - hfsq + s (hfsq + R), hfsq = f^2 / 2, R = sum_k>=1 2 s^(2k) / (2k+1)
  // (the arrangement of fdlibm's e_log.c, with Taylor coefficients). |s| < 0.1716, so the series
  // has converged below 2^-53 relative after the s^22 term.
  const double f = m - 1.0;
  const double ff = f * f;
  const double hfsq = 0.5 * ff;
  const double den = 2.0 + f;
  const double s = f / den;
  const double z = s * s;
  double r = 2.0 / 23.0;
  for (int k = 21; k >= 3; k -= 2) {
    const double t = r * z;
    r = t + 2.0 / static_cast<double>(k);
  }
  const double big_r = r * z;
  // e ln 2 in two parts: the high part has 32 significant bits, so e * hi is exact.
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double de = static_cast<double>(e);
  const double sum = hfsq + big_r;
  const double corr = s * sum;
  const double lo = de * kLn2Lo;
  const double inner = corr + lo;
  const double diff = hfsq - inner;
  const double head = diff - f;
  const double hi = de * kLn2Hi;
  return hi - head;
}

}  // namespace

double sample_normal(Rng& rng, double mean, double sd) {
  double u = 0.0, v = 0.0, s = 0.0;
  do {
    u = 2.0 * rng.uniform01() - 1.0;
    v = 2.0 * rng.uniform01() - 1.0;
    const double uu = u * u;
    const double vv = v * v;
    s = uu + vv;
  } while (s >= 1.0 || s == 0.0);
  const double l = log_positive(s);  // s in (0, 1): portable_log(s) without its checks
  const double m2l = -2.0 * l;
  const double q = m2l / s;
  const double z = u * std::sqrt(q);  // sqrt is correctly rounded (IEEE 754)
  const double scaled = sd * z;
  return mean + scaled;
}

std::uint64_t sample_index(Rng& rng, std::uint64_t n) {
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t limit = max - (max % n + 1) % n;  // largest multiple of n, minus one
  std::uint64_t x = rng.next();
  while (x > limit) x = rng.next();
  return x % n;
}

double portable_log(double x) {
  if (std::isnan(x) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  return log_positive(x);
}

}  // namespace coxswain
