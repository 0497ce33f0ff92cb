#pragma once
// evals.csv of a tuning run: one row per candidate evaluated, appended as the run goes, read back
// on --resume (docs/tune.md "Outputs").
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "coxswain/experiment/tune.hpp"

namespace coxswain::detail {

inline constexpr const char* kEvalsCsv = "evals.csv";
inline constexpr const char* kSpecCopy = "tune.spec.yaml";

/// The header: eval, stage, the parameter keys, objective, then per scenario <label>.objective,
/// <label>.failed and <label>.<metric> for each objective term.
std::vector<std::string> evals_header(const TuneSpec& spec);

/// The row of candidate number `eval`, first proposed by `stage`.
std::string evals_line(std::uint64_t eval, const char* stage, const TuneCandidate& c);

/// The candidates of an evals.csv text, by their exact parameter values: objective per x.
/// Throws ScenarioError (naming `file` and the line) when the text does not belong to `spec`.
/// A last line without its newline (the run was killed while writing it) is dropped;
/// `kept_bytes` is the length of the text that remains.
std::map<std::vector<double>, double> read_evals(const TuneSpec& spec, const std::string& text,
                                                 const std::string& file, std::size_t& kept_bytes);

}  // namespace coxswain::detail
