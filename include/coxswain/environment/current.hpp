#pragma once
// Ocean currents (docs/model.md, "Environment"): irrotational, uniform in space, given in NED.
// A constant one, or a slowly varying one whose speed and direction are first-order Gauss-Markov
// processes bounded by a saturating element (Fossen 2021, Handbook of Marine Craft Hydrodynamics
// and Motion Control, 2nd ed., sec. 10.3: V_c' + mu V_c = w, V_min <= V_c <= V_max; the same for
// the direction). The current enters the vessel models through the relative velocity
// nu_r = nu - nu_c (maneuvering_model.hpp, otter.hpp).
//
// Wind and waves are this room's too (wind.hpp, waves.hpp, weather.hpp): their loads are added to
// the generalized force b on its way into the plant, once per control period.
#include <cstdint>

#include "coxswain/core/random.hpp"
#include "coxswain/core/types.hpp"

namespace coxswain {

/// The slow variation of a current around its mean: each of speed and direction a first-order
/// Gauss-Markov deviation x' = -x / T + w with stationary standard deviation sigma, held within
/// its bounds.
struct CurrentVariation {
  double time_constant = 0.0;    ///< T = 1 / mu (s); 0: no variation (a constant current)
  double speed_std = 0.0;        ///< sigma of the speed (m/s)
  double direction_std = 0.0;    ///< sigma of the direction (rad)
  double speed_min = 0.0;        ///< bounds of the speed (m/s), around the mean
  double speed_max = 0.0;        ///< largest speed of the varying part (m/s)
  double direction_bound = 0.0;  ///< |direction - mean direction| <= this (rad)
  std::uint64_t seed = 1;        ///< seed of the variation's random process
};

/// A current: its mean and its slowly varying part (docs/model.md, "Currents").
struct CurrentSpec {
  CurrentVelocity mean;        ///< the constant current, or the mean of the varying one
  CurrentVariation variation;  ///< the slowly varying part (Gauss-Markov)
  /// Whether the current varies in time.
  bool varying() const { return variation.time_constant > 0.0; }
  /// Whether there is any current.
  bool active() const { return mean.speed > 0.0 || varying(); }
};

/// The current sampled once per period h: constant, or the Gauss-Markov processes advanced by
/// their exact discretization x_{k+1} = a x_k + sigma sqrt(1 - a^2) n_k, a = exp(-h / T), n_k
/// standard normal (seeded, portable samples), each then clamped to its bounds. Fixed size,
/// allocation-free.
class CurrentProcess {
 public:
  CurrentProcess() : rng_(1) {}
  /// The current's process for control period h.
  CurrentProcess(const CurrentSpec& spec, double h);
  /// The current over the period now starting.
  const CurrentVelocity& now() const { return now_; }
  /// To the next period.
  void advance();

 private:
  CurrentSpec spec_;
  double a_ = 1.0, gain_speed_ = 0.0, gain_direction_ = 0.0;
  double dev_speed_ = 0.0, dev_direction_ = 0.0;
  CurrentVelocity now_;
  Rng rng_;
};

}  // namespace coxswain
