#pragma once
// tune.md: the best gains against the starting gains, on every scenario and draw the tuner saw
// and on the held-out draws (docs/tune.md "Outputs").
#include <string>
#include <vector>

#include "coxswain/experiment/tune.hpp"

namespace coxswain::detail {

/// One draw's values, as written into the scenario: "initial_state.y=3.2, ...".
struct DrawLabel {
  std::vector<std::string> values;  // "key=value" of the vary axes
};

/// The markdown of a finished tuning run. draws[s][d] labels draw d of scenario s (seen draws
/// first, then the held-out ones, in replicate order).
std::string tune_markdown(const TuneResult& r, long long budget,
                          const std::vector<std::vector<DrawLabel>>& draws);

}  // namespace coxswain::detail
