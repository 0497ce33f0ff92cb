// The tuning objective's arithmetic (tune.hpp, docs/tune.md "The objective"): a run's cost, and
// the aggregate of a scenario's costs over its draws.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "coxswain/experiment/tune.hpp"

namespace coxswain {

double tune_run_cost(const TuneObjective& objective, const EvaluationRow& row) {
  if (row.status != EvaluationStatus::ok) return objective.penalty;
  double cost = 0.0;
  for (const TuneTerm& t : objective.terms) {
    const double m = t.index < row.metrics.size() ? row.metrics[t.index] : NAN;
    if (t.weight == 0.0) continue;  // a zero weight ignores the metric, NaN ("never") included
    if (!std::isfinite(m)) return objective.penalty;
    cost += t.weight * m;
  }
  return std::isfinite(cost) ? cost : objective.penalty;
}

double tune_aggregate(const TuneObjective& objective, std::vector<double> costs) {
  if (costs.empty()) return 0.0;
  switch (objective.aggregate) {
    case TuneAggregate::mean:
      return std::accumulate(costs.begin(), costs.end(), 0.0) / static_cast<double>(costs.size());
    case TuneAggregate::worst:
      return *std::max_element(costs.begin(), costs.end());
    case TuneAggregate::percentile: {
      // Hyndman and Fan (1996), definition 7: h = (n - 1) p, between order statistics
      // floor(h) and floor(h) + 1 (0-based), linearly.
      std::sort(costs.begin(), costs.end());
      const double h = static_cast<double>(costs.size() - 1) * objective.percentile / 100.0;
      const auto lo = static_cast<std::size_t>(std::floor(h));
      const std::size_t hi = std::min(lo + 1, costs.size() - 1);
      return costs[lo] + (h - static_cast<double>(lo)) * (costs[hi] - costs[lo]);
    }
  }
  return 0.0;
}

}  // namespace coxswain
