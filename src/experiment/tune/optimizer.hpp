#pragma once
// The two optimizer stages of a tuning run, from NLopt (Johnson, The NLopt nonlinear-optimization
// package): a global derivative-free stage on the unit box, then a local one from the best point
// found (docs/tune.md "Optimizers").
#include <functional>
#include <string>
#include <vector>

#include "coxswain/experiment/tune.hpp"

namespace coxswain::detail {

/// The objective of a candidate in unit coordinates z in [0, 1]^n; `stage` is "start", "global"
/// or "local". It may throw: the optimization stops and optimize() rethrows.
using UnitObjective = std::function<double(const std::vector<double>& z, const char* stage)>;

/// Evaluates z0 ("start"), then runs spec.global with round((budget - 1) * fraction) calls and
/// spec.local with what remains, from the best z so far. NLopt's random generator is seeded with
/// spec.seed, so the sequence of candidates depends on the SPEC and the objective's values alone.
/// Calls `f` at most `budget` times.
void optimize(const TuneSpec& spec, long long budget, const std::vector<double>& z0,
              const UnitObjective& f);

}  // namespace coxswain::detail
