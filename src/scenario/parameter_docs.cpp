#include "coxswain/scenario/parameter_docs.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "coxswain/scenario/scenario.hpp"

namespace coxswain {
namespace {

/// visit_params() visitor that writes one Markdown row per key.
class TableWriter {
 public:
  void number(const char* key, double& v, Range range, const char* unit, const char* doc) {
    std::ostringstream d;
    d.precision(12);
    if (is_auto(v))
      d << "auto";
    else if (std::isinf(v))
      d << "none";  // an optional bound, off unless given (Range::or_unlimited)
    else
      d << v;
    row(key, d.str(), unit && *unit ? unit : "-", range.describe(), doc);
  }
  void integer(const char* key, int& v, int lo, int hi, const char* doc) {
    row(key, std::to_string(v), "-",
        "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", doc);
  }
  void flag(const char* key, bool& v, const char* doc) {
    row(key, v ? "true" : "false", "-", "true / false", doc);
  }
  void choice(const char* key, std::string& v, std::initializer_list<const char*> allowed,
              const char* doc) {
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : " / ") + std::string(a);
    row(key, v, "-", list, doc);
  }
  void degrees(const char* key, double& rad, Range range, const char* doc) {
    std::ostringstream d;
    d.precision(12);
    d << rad * 180.0 / 3.14159265358979323846;
    row(key, d.str(), "deg", range.describe(), doc);
  }
  void unsigned64(const char* key, std::uint64_t& v, const char* doc) {
    row(key, std::to_string(v), "-", "an integer in [0, 2^64 - 1]", doc);
  }
  void text(const char* key, std::string& v, const char* doc) {
    row(key, v.empty() ? "\"\"" : v, "-", "text", doc);
  }
  /// Rows of a nested section, their keys prefixed with `prefix.`.
  template <class Params>
  void section(const std::string& prefix, Params p) {
    TableWriter inner;
    visit_params(inner, p);
    std::istringstream in(inner.str());
    for (std::string line; std::getline(in, line);)
      out_ << "| `" << prefix << "." << line.substr(3) << "\n";
  }
  std::string str() const { return out_.str(); }

 private:
  void row(const char* key, const std::string& def, const std::string& unit,
           const std::string& range, const char* doc) {
    out_ << "| `" << key << "` | " << def << " | " << unit << " | " << range << " | " << doc
         << " |\n";
  }
  std::ostringstream out_;
};

template <class Params>
std::string table_of(Params p) {
  TableWriter w;
  visit_params(w, p);
  return "| key | default | unit | range | meaning |\n|---|---|---|---|---|\n" + w.str();
}

/// environment.wind: the mean wind and, under gusts, its gusts.
std::string wind_table() {
  TableWriter w;
  WindSpec spec;
  visit_params(w, spec);
  w.section("gusts", WindGusts{});
  return "| key | default | unit | range | meaning |\n|---|---|---|---|---|\n" + w.str();
}

}  // namespace

std::string parameter_table_markdown(const std::string& type) {
  if (type == "aftc") return table_of(AftcParams{});
  if (type == "annc") return table_of(AnncParams{});
  if (type == "los-pid") return table_of(LosPidParams{});
  if (type == "guidance") return table_of(GuidanceParams{});
  if (type == "speed") return table_of(SpeedParams{});
  if (type == "vessel") return table_of(ManeuveringTerms{});
  if (type == "otter") return table_of(OtterParams{});
  if (type == "navigation") return table_of(NavigationParams{});
  if (type == "wind") return wind_table();
  if (type == "waves") return table_of(WaveSpec{});
  if (type == "vessel-wind") return table_of(WindCoefficients{});
  if (type == "hull") return table_of(WaveHull{});
  throw std::invalid_argument("no parameter table '" + type +
                              "' (aftc, annc, los-pid, guidance, speed, vessel, otter, navigation, "
                              "wind, waves, vessel-wind, hull)");
}

std::string resolved_table_markdown(const Scenario& s) {
  std::ostringstream out;
  out << "| key | value | set by |\n|---|---|---|\n";
  for (const ResolvedKey& k : explain_aftc_params(s.controller.aftc, controller_context(s)))
    out << "| `" << k.key << "` | " << k.value << " | " << k.rule << " |\n";
  return out.str();
}

}  // namespace coxswain
