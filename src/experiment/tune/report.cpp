// tune.md (report.hpp).
#include "report.hpp"

#include <cmath>
#include <cstdio>

#include "../campaign/random.hpp"

namespace coxswain::detail {
namespace {

std::string num(double v) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string change(double start, double best) {
  if (!(std::abs(start) > 0) || !std::isfinite(start) || !std::isfinite(best)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f %%", 100.0 * (best - start) / std::abs(start));
  return buf;
}

const char* aggregate_name(const TuneObjective& o) {
  switch (o.aggregate) {
    case TuneAggregate::mean:
      return "mean";
    case TuneAggregate::worst:
      return "worst case (maximum)";
    case TuneAggregate::percentile:
      return "percentile";
  }
  return "";
}

void per_draw(std::string& md, const TuneResult& r, std::size_t s, bool held,
              const std::vector<DrawLabel>& labels) {
  const TuneScenario& sc = r.spec.scenarios[s];
  const auto& a = held ? r.start_held_out.scenarios[s] : r.start.scenarios[s];
  const auto& b = held ? r.best_held_out.scenarios[s] : r.best.scenarios[s];
  const std::uint64_t first = held ? sc.draws : 0;
  for (std::size_t d = 0; d < a.costs.size(); ++d) {
    const auto& l = labels[first + d].values;
    std::string v;
    for (const auto& x : l) v += (v.empty() ? "" : ", ") + x;
    md += "| " + std::to_string(first + d) + (held ? " (held out)" : "") + " | " +
          (v.empty() ? "(the scenario itself)" : v) + " | " + num(a.costs[d]) + " | " +
          num(b.costs[d]) + " |\n";
  }
}

}  // namespace

std::string tune_markdown(const TuneResult& r, long long budget,
                          const std::vector<std::vector<DrawLabel>>& draws) {
  const TuneSpec& spec = r.spec;
  const TuneObjective& o = spec.objective;
  std::string md = "# Tuning " + spec.name + "\n\n";
  md += "SPEC `" + spec.file + "`, seed " + std::to_string(spec.seed) + ", " +
        std::to_string(r.evaluations) + " candidates evaluated (budget " + std::to_string(budget) +
        "); optimizer " + spec.global.algorithm + " (global) then " + spec.local.algorithm +
        " (local), NLopt.\n\n";
  std::string terms;
  for (const auto& t : o.terms)
    terms += (terms.empty() ? "" : " + ") + num(t.weight) + " " + t.metric;
  md += "Cost of a run: " + terms + ", or " + num(o.penalty) +
        " when it diverged or a weighted metric has no value. Per scenario the " +
        aggregate_name(o) +
        (o.aggregate == TuneAggregate::percentile ? " " + num(o.percentile) : std::string()) +
        " of its draws' costs; the objective is the weighted sum over the scenarios.\n\n";
  md += "## Gains\n\n| key | start | best | min | max | scale |\n|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const auto& p = spec.parameters[i];
    md += "| " + p.key + " | " + format_double(r.start.x[i]) + " | " + format_double(r.best.x[i]) +
          " | " + num(p.min) + " | " + num(p.max) + " | " + (p.log ? "log" : "linear") + " |\n";
  }
  md += "\n## Objective\n\n| draws | start | best | change |\n|---|---|---|---|\n";
  md += "| seen by the tuner | " + num(r.start.objective) + " | " + num(r.best.objective) + " | " +
        change(r.start.objective, r.best.objective) + " |\n";
  std::uint64_t held = 0;
  for (const auto& s : spec.scenarios) held += s.held_out;
  if (held)
    md += "| held out (never seen) | " + num(r.start_held_out.objective) + " | " +
          num(r.best_held_out.objective) + " | " +
          change(r.start_held_out.objective, r.best_held_out.objective) + " |\n";
  else
    md +=
        "\nNo held-out draws (held_out: 0 on every scenario): nothing shows how the gains do on "
        "draws the tuner did not see.\n";
  if (held) {
    const bool better = r.best_held_out.objective < r.start_held_out.objective;
    md += std::string("\nOn the held-out draws the best gains are ") +
          (better ? "better" : "not better") + " than the starting gains.\n";
  }
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    const TuneScenario& sc = spec.scenarios[s];
    md += "\n## " + sc.label + "\n\n`" + sc.scenario + "`" +
          (sc.controller.empty() ? "" : ", controller " + sc.controller) + ", weight " +
          num(sc.weight) + ", " + std::to_string(sc.draws) + " draws seen, " +
          std::to_string(sc.held_out) + " held out (seed " + std::to_string(sc.plan.seed) +
          ").\n\n";
    md += "| | start | best |\n|---|---|---|\n";
    md += "| aggregate, seen | " + num(r.start.scenarios[s].value) + " | " +
          num(r.best.scenarios[s].value) + " |\n";
    if (sc.held_out)
      md += "| aggregate, held out | " + num(r.start_held_out.scenarios[s].value) + " | " +
            num(r.best_held_out.scenarios[s].value) + " |\n";
    md += "| runs with the penalty, seen | " + std::to_string(r.start.scenarios[s].failed) + " | " +
          std::to_string(r.best.scenarios[s].failed) + " |\n";
    for (std::size_t t = 0; t < o.terms.size(); ++t)
      md += "| mean " + o.terms[t].metric + ", seen | " + num(r.start.scenarios[s].means[t]) +
            " | " + num(r.best.scenarios[s].means[t]) + " |\n";
    md += "\n| draw | values | cost, start | cost, best |\n|---|---|---|---|\n";
    per_draw(md, r, s, false, draws[s]);
    if (sc.held_out) per_draw(md, r, s, true, draws[s]);
  }
  return md;
}

}  // namespace coxswain::detail
