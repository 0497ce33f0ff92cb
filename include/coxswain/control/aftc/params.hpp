#pragma once
// AFTC's parameters, in two types:
// - AftcParams, as a scenario writes them (controller.aftc.*): the profile, the paper's law's
//   gains (AftcLawParams) and each robust unit's own, `auto` wherever a rule applies;
// - AftcConfig, as the controller runs them: every value resolved by the profile's rules
//   (resolve_aftc_params(); docs/equations.md, "Gains from the vessel").
// Two profiles (docs/equations.md, "Profiles"):
// - `paper`: the published laws; every `auto` value is the Sec. 6.1.1 value (or the choice of
//   docs/equations.md where the paper is silent) and every unit is off;
// - `robust` (the default): the same laws with the units switched on, and every `auto` gain
//   derived from the vessel, the path speed and h.
// A number given explicitly always wins over its rule, in both profiles.
#include <string>
#include <vector>

#include "coxswain/control/aftc/actuator_lag.hpp"
#include "coxswain/control/aftc/beta_windup_guard.hpp"
#include "coxswain/control/aftc/command_filter.hpp"
#include "coxswain/control/aftc/course_to_heading.hpp"
#include "coxswain/control/aftc/law.hpp"
#include "coxswain/control/aftc/network_bounds.hpp"
#include "coxswain/control/aftc/noise_filter.hpp"
#include "coxswain/control/aftc/rules.hpp"
#include "coxswain/control/aftc/scaled_cross_term.hpp"
#include "coxswain/control/aftc/side_force_channel.hpp"
#include "coxswain/control/aftc/turn_slowdown.hpp"
#include "coxswain/control/aftc/virtual_rate_bound.hpp"

namespace coxswain {

/// controller.aftc as a scenario writes it: the profile, the law's keys and each unit's.
struct AftcParams {
  AftcProfile profile = AftcProfile::robust;  ///< which rules resolve the `auto` values
  AftcLawParams law;                          ///< the paper's gains and options
  CourseToHeadingParams course_to_heading;    ///< the course-to-heading correction
  SideForceChannelParams side_force;          ///< the side force the correction takes
  ActuatorLagParams actuator_lag;             ///< the lag of the force the FCDO sees
  BetaWindupGuardParams beta_windup_guard;    ///< when eq. (18) holds beta_hat
  NetworkBoundsParams network_bounds;         ///< the networks' gains and projection
  TurnSlowdownParams turn_slowdown;           ///< u_d reduced in a turn
  VirtualRateBoundParams virtual_rate_bound;  ///< the bound on r_d
  ScaledCrossTermParams scaled_cross_term;    ///< vartheta scaled by |y_e|
  CommandFilterParams command_filter;         ///< the command's low pass
  NoiseFilterParams noise_filter;             ///< d_hat's and psi_dc'''s low pass

  /// The paper profile: every value its rule's (Sec. 6.1.1), every unit off.
  static AftcParams paper();
};

/// "robust" or "paper".
const char* profile_name(AftcProfile p);
/// The profile named `name`; throws std::invalid_argument for another name.
AftcProfile parse_profile(const std::string& name);

/// The keys of controller.aftc, in this order: the profile, the law's, each unit's.
template <class V>
void visit_params(V& v, AftcParams& p) {
  std::string profile = profile_name(p.profile);
  v.choice("profile", profile, {"robust", "paper"},
           "robust: mechanisms beyond the paper on, auto gains from the vessel; paper: Sec. 6.1.1");
  p.profile = parse_profile(profile);
  visit_params(v, p.law);
  visit_params(v, p.course_to_heading);
  visit_params(v, p.side_force);
  visit_params(v, p.actuator_lag);
  visit_params(v, p.beta_windup_guard);
  visit_params(v, p.network_bounds);
  visit_params(v, p.turn_slowdown);
  visit_params(v, p.virtual_rate_bound);
  visit_params(v, p.scaled_cross_term);
  visit_params(v, p.command_filter);
  visit_params(v, p.noise_filter);
}

/// Every value resolved: what the controller runs.
struct AftcConfig {
  AftcProfile profile = AftcProfile::paper;     ///< the profile that resolved it
  AftcLawConfig law;                            ///< the paper's law
  CourseToHeading::Config course_to_heading;    ///< see CourseToHeading
  SideForceChannel::Config side_force;          ///< see SideForceChannel
  ActuatorLag::Config actuator_lag;             ///< see ActuatorLag
  BetaWindupGuard::Config beta_windup_guard;    ///< see BetaWindupGuard
  NetworkBounds::Config network_bounds;         ///< see NetworkBounds
  TurnSlowdown::Config turn_slowdown;           ///< see TurnSlowdown
  VirtualRateBound::Config virtual_rate_bound;  ///< see VirtualRateBound
  ScaledCrossTerm::Config scaled_cross_term;    ///< see ScaledCrossTerm
  CommandFilter::Config command_filter;         ///< see CommandFilter
  NoiseFilter::Config noise_filter;             ///< see NoiseFilter
};

/// Every `auto` value replaced by its rule for the profile of p and the vessel of ctx; values
/// given explicitly are kept. With `log`, what set each key is recorded there. Pure function.
AftcConfig resolve_aftc_params(const AftcParams& p, const ControllerContext& ctx,
                               RuleLog* log = nullptr);
/// The resolved values written back as parameters, nothing left auto (what summary.json's
/// aftc_resolved and `coxswain keys aftc --resolved` print).
AftcParams resolved_params(const AftcConfig& c);

/// One resolved key: its value as text and what set it (RuleLog).
struct ResolvedKey {
  std::string key;    ///< the key under controller.aftc, e.g. "k_psi"
  std::string value;  ///< the resolved value as text
  std::string rule;   ///< what set it: "given", "default" or a rule
};
/// Every key of controller.aftc resolved for p and ctx, in visit order, with its rule.
std::vector<ResolvedKey> explain_aftc_params(const AftcParams& p, const ControllerContext& ctx);

/// Throws std::invalid_argument naming the first field outside its range (the ranges of
/// visit_params; `auto` admitted where documented), or TD coefficients that are not Hurwitz.
void validate(const AftcParams& p);

}  // namespace coxswain
