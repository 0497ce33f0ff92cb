// evals.csv (evals.hpp).
#include "evals.hpp"

#include <charconv>
#include <cmath>

#include "../campaign/csv.hpp"
#include "../campaign/random.hpp"

namespace coxswain::detail {
namespace {

std::string number(double v) {
  return std::isfinite(v) ? format_double(v) : "";
}

bool parse_double(const std::string& s, double& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

std::vector<std::string> evals_header(const TuneSpec& spec) {
  std::vector<std::string> h = {"eval", "stage"};
  for (const auto& p : spec.parameters) h.push_back(p.key);
  h.emplace_back("objective");
  for (const auto& s : spec.scenarios) {
    h.push_back(s.label + ".objective");
    h.push_back(s.label + ".failed");
    for (const auto& t : spec.objective.terms) h.push_back(s.label + "." + t.metric);
  }
  return h;
}

std::string evals_line(std::uint64_t eval, const char* stage, const TuneCandidate& c) {
  std::vector<std::string> f = {std::to_string(eval), stage};
  for (const double x : c.x) f.push_back(number(x));
  f.push_back(number(c.objective));
  for (const auto& s : c.scenarios) {
    f.push_back(number(s.value));
    f.push_back(std::to_string(s.failed));
    for (const double m : s.means) f.push_back(number(m));
  }
  return join_csv(f);
}

std::map<std::vector<double>, double> read_evals(const TuneSpec& spec, const std::string& text,
                                                 const std::string& file, std::size_t& kept_bytes) {
  const auto bad = [&](std::size_t line, const std::string& what) {
    return ScenarioError({{file, static_cast<int>(line), 0, "",
                           what + "; it does not belong to this SPEC (start again without "
                                  "--resume, or with --force)"}});
  };
  kept_bytes = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  const std::vector<std::string> header = evals_header(spec);
  std::map<std::vector<double>, double> memo;
  std::size_t pos = 0, line = 0;
  std::vector<std::string> fields;
  while (pos < kept_bytes) {
    const std::size_t end = text.find('\n', pos);
    const std::string row = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (!split_csv(row, fields)) throw bad(line, "unbalanced quote");
    if (line == 1) {
      if (fields != header) throw bad(line, "another header than this SPEC's");
      continue;
    }
    if (fields.size() != header.size()) throw bad(line, "a row with another number of fields");
    std::uint64_t eval = 0;
    if (!parse_u64(fields[0], eval) || eval != line - 2) throw bad(line, "rows out of order");
    std::vector<double> x(spec.parameters.size());
    double objective = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!parse_double(fields[2 + i], x[i])) throw bad(line, "a parameter that is no number");
    if (!parse_double(fields[2 + x.size()], objective)) throw bad(line, "no objective");
    memo.emplace(std::move(x), objective);
  }
  if (line == 0) throw bad(1, "no header");
  return memo;
}

}  // namespace coxswain::detail
