#pragma once
// Internals of the campaign runner shared by its sources (not installed).
#include <cstdint>
#include <string>
#include <string_view>

namespace coxswain::detail {

/// 64-bit FNV-1a.
std::uint64_t fnv1a64(std::string_view text);

/// The SplitMix64 output function (a bijection of 64-bit words).
std::uint64_t splitmix64_mix(std::uint64_t z);

/// The key of the random stream of one axis of one replicate: a function of (seed, replicate,
/// key path) alone.
std::uint64_t stream_key(std::uint64_t seed, std::uint64_t replicate, std::string_view key);

/// xoshiro256** (Blackman and Vigna), its state filled from a SplitMix64 sequence started at
/// `key`. Every sampler below uses IEEE basic operations only, so a sample is the same double on
/// every platform and compiler (floating-point contraction is disabled for the source).
class Rng {
 public:
  explicit Rng(std::uint64_t key);
  std::uint64_t next();
  /// Uniform on [0, 1) with 53 random bits: k * 2^-53.
  double uniform01();

 private:
  std::uint64_t s_[4];
};

/// Uniform on [a, b].
double sample_uniform(Rng& rng, double a, double b);
/// Normal(mean, sd) by Marsaglia's polar method with portable_log().
double sample_normal(Rng& rng, double mean, double sd);
/// Uniform on {0, ..., n - 1}, exactly (rejection of the biased top of the 64-bit range).
std::uint64_t sample_index(Rng& rng, std::uint64_t n);

/// Shortest decimal text that reads back as exactly `v` ('.' decimal point, any locale).
std::string format_double(double v);

}  // namespace coxswain::detail
