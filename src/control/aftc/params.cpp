#include "coxswain/control/aftc/params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace coxswain {
namespace {

/// visit_params() visitor that writes every key's value as text, in visit order.
struct ValueWriter {
  std::vector<ResolvedKey>& out;
  static std::string text(double x) {
    std::ostringstream os;
    os.precision(17);
    os << x;
    return os.str();
  }
  void number(const char* k, double& x, Range, const char*, const char*) {
    out.push_back({k, text(x), ""});
  }
  void flag(const char* k, bool& x, const char*) { out.push_back({k, x ? "true" : "false", ""}); }
  void choice(const char* k, std::string& x, std::initializer_list<const char*>, const char*) {
    out.push_back({k, x, ""});
  }
};

/// The default of every key (the type's own), for telling a default from a given value.
struct DefaultFinder {
  const std::string& key;
  std::string value;
  void number(const char* k, double& x, Range, const char*, const char*) {
    if (key == k) value = ValueWriter::text(x);
  }
  void flag(const char* k, bool& x, const char*) {
    if (key == k) value = x ? "true" : "false";
  }
  void choice(const char* k, std::string& x, std::initializer_list<const char*>, const char*) {
    if (key == k) value = x;
  }
};

}  // namespace

const char* profile_name(AftcProfile p) {
  return p == AftcProfile::paper ? "paper" : "robust";
}

AftcProfile parse_profile(const std::string& name) {
  if (name == "robust") return AftcProfile::robust;
  if (name == "paper") return AftcProfile::paper;
  throw std::invalid_argument("profile must be one of: robust, paper (got '" + name + "')");
}

AftcParams AftcParams::paper() {
  AftcParams p;
  p.profile = AftcProfile::paper;
  return p;
}

AftcConfig resolve_aftc_params(const AftcParams& p, const ControllerContext& ctx, RuleLog* log) {
  RuleContext rc(ctx, p.profile);
  AftcConfig c;
  c.profile = p.profile;
  // The law's gains first: the units' rules read them.
  c.law = resolve_law(p.law, rc);
  const AftcLawConfig& law = c.law;
  c.course_to_heading = CourseToHeading::resolve(p.course_to_heading, law.Delta, rc);
  c.side_force = SideForceChannel::resolve(p.side_force,
                                           c.course_to_heading.mode == CourseToHeading::Mode::model,
                                           law.heading_cross_weight, law.k_r, law.k_psi, rc);
  c.actuator_lag = ActuatorLag::resolve(p.actuator_lag, rc);
  c.beta_windup_guard = BetaWindupGuard::resolve(p.beta_windup_guard, law.Delta, rc);
  c.network_bounds =
      NetworkBounds::resolve(p.network_bounds, law.k_r, law.k_psi, law.k_u, law.c_r, law.c_u, rc);
  c.turn_slowdown = TurnSlowdown::resolve(p.turn_slowdown, rc);
  c.virtual_rate_bound = VirtualRateBound::resolve(p.virtual_rate_bound, rc);
  c.scaled_cross_term = ScaledCrossTerm::resolve(p.scaled_cross_term, law.Delta, rc);
  c.command_filter = CommandFilter::resolve(p.command_filter, rc);
  c.noise_filter = NoiseFilter::resolve(p.noise_filter, rc);
  if (log) *log = rc.log;
  return c;
}

AftcParams resolved_params(const AftcConfig& c) {
  AftcParams p;
  p.profile = c.profile;
  p.law = params_of(c.law);
  p.course_to_heading = CourseToHeading::params_of(c.course_to_heading);
  p.side_force = SideForceChannel::params_of(c.side_force);
  p.actuator_lag = ActuatorLag::params_of(c.actuator_lag);
  p.beta_windup_guard = BetaWindupGuard::params_of(c.beta_windup_guard);
  p.network_bounds = NetworkBounds::params_of(c.network_bounds);
  p.turn_slowdown = TurnSlowdown::params_of(c.turn_slowdown);
  p.virtual_rate_bound = VirtualRateBound::params_of(c.virtual_rate_bound);
  p.scaled_cross_term = ScaledCrossTerm::params_of(c.scaled_cross_term);
  p.command_filter = CommandFilter::params_of(c.command_filter);
  p.noise_filter = NoiseFilter::params_of(c.noise_filter);
  return p;
}

std::vector<ResolvedKey> explain_aftc_params(const AftcParams& p, const ControllerContext& ctx) {
  RuleLog log;
  AftcParams resolved = resolved_params(resolve_aftc_params(p, ctx, &log));
  std::vector<ResolvedKey> keys;
  ValueWriter w{keys};
  visit_params(w, resolved);
  AftcParams given = p, defaults;
  for (ResolvedKey& k : keys) {
    if (const char* rule = log.rule_of(k.key)) {
      k.rule = rule;
      continue;
    }
    // No rule: a fixed default, unless the scenario gave another value.
    DefaultFinder now{k.key, {}}, fixed{k.key, {}};
    visit_params(now, given);
    visit_params(fixed, defaults);
    k.rule = now.value != fixed.value ? "given" : "default";
  }
  return keys;
}

void validate(const AftcParams& p) {
  AftcParams copy = p;
  check_ranges(copy);
  validate(p.law);
}

}  // namespace coxswain
