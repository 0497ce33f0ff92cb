#pragma once
// Course-to-heading correction, robust AFTC (docs/equations.md, "Course-to-heading correction"):
// the heading eq. (17) asks for is taken as a course, and the heading that flies it is
//   psi_d = gamma_p - beta_m - atan(y_e / Delta + beta_hat),
// beta_m the sideslip the vessel has or will have, low-passed with time constant T_beta:
//   measured  beta_m = atan(v / max(|u|, u_d / 2)), clamped to beta_max;
//   model     beta_m = atan(v_s / u), v_s the sway of the nominal model's steady turn on the
//             path's curvature (read U T_p ahead) under the side force b_v of the side-force
//             channel (side_force_channel.hpp): for a hull whose course first answers a turn the
//             wrong way, where the measured sideslip closes a loop through psi_d.
// beta_hat then keeps what no measurement or model shows (a current, a bias). The guidance
// (guidance/ialos.hpp) subtracts beta_m; this unit holds what that needs of the hull.
#include <optional>

#include "coxswain/control/aftc/rules.hpp"
#include "coxswain/core/math.hpp"
#include "coxswain/core/types.hpp"
#include "coxswain/guidance/path_frame.hpp"
#include "coxswain/vessel/steady_state.hpp"

namespace coxswain {

/// controller.aftc.sideslip_compensation as a scenario writes it: auto (robust: model where the
/// course answers a turn the wrong way first, else on; paper: off), on (the measured sideslip),
/// off, model (the nominal model's steady-turn sideslip).
enum class SideslipCompensation { automatic, on, off, model };

/// The course-to-heading correction as a scenario writes it (controller.aftc.*).
struct CourseToHeadingParams {
  /// Which sideslip beta_m is: measured, of the model, none.
  SideslipCompensation sideslip_compensation = SideslipCompensation::automatic;
  double sideslip_filter_time = kAuto;  ///< T_beta (s); 0 = unfiltered
  double sideslip_preview_time =
      kAuto;  ///< T_p (s), model only; 0 = the curvature under the vessel
};

/// "auto", "on", "off" or "model".
const char* sideslip_compensation_name(SideslipCompensation s);
/// The mode named `name` ("true" and "false" read as on and off); throws
/// std::invalid_argument naming the key for another name.
SideslipCompensation parse_sideslip_compensation(const std::string& name);

/// The keys of the course-to-heading correction.
template <class V>
void visit_params(V& v, CourseToHeadingParams& p) {
  std::string mode = sideslip_compensation_name(p.sideslip_compensation);
  v.choice("sideslip_compensation", mode, {"auto", "on", "off", "true", "false", "model"},
           "robust: psi_d of eq. (17) corrected by the measured sideslip atan(v / u) (on), or by "
           "the nominal model's steady-turn sideslip on the path's curvature (model); auto = "
           "model where the course answers a turn the wrong way first, else on");
  p.sideslip_compensation = parse_sideslip_compensation(mode);
  v.number("sideslip_filter_time", p.sideslip_filter_time, Range::nonnegative().or_auto(), "s",
           "robust, with sideslip_compensation: time constant of the low pass the compensated "
           "sideslip goes through; auto = 0.1 Delta / u_d (0.2 with model or noisy sensors); 0 = "
           "unfiltered");
  v.number("sideslip_preview_time", p.sideslip_preview_time, Range::nonnegative().or_auto(), "s",
           "robust, with sideslip_compensation model: the path's curvature read U times this "
           "ahead; auto = sideslip_filter_time + 0.15 Delta / u_d with model, else 0");
}

/// The heading correction beta_m that makes psi_d of eq. (17) a course: the measured sideslip or
/// the nominal model's steady-turn sideslip on the path's curvature, low-passed.
class CourseToHeading {
 public:
  /// The sideslip beta_m is taken from.
  enum class Mode {
    off,       ///< no correction: beta_m = 0
    measured,  ///< atan(v / max(|u|, u_d / 2)), clamped to beta_max
    model,     ///< atan(v_s / u), v_s the nominal model's steady-turn sway
  };
  /// The resolved correction.
  struct Config {
    Mode mode = Mode::off;      ///< the sideslip taken
    double filter_time = 0.0;   ///< T_beta (s); 0 = unfiltered
    double preview_time = 0.0;  ///< T_p (s); 0 = the curvature under the vessel
  };
  /// The correction's state.
  struct State {
    double filtered = 0.0;  ///< the low-passed beta_m (rad)
    bool started = false;   ///< false until the first period has set `filtered`
    SwayGuess guess;        ///< model: the last period's steady-turn sway and slope
    /// Equal when every state is equal.
    bool operator==(const State&) const = default;
  };
  /// One period's result, for advance().
  struct Output {
    double raw = 0.0;  ///< this period's beta_m before the low pass (rad)
    SwayGuess guess;   ///< model: this period's root
  };

  /// Robust: model where the course has a right-half-plane zero (course_response()), else
  /// measured; T_beta = 0.1 Delta / u_d (0.2 with model or noisy sensors); T_p = T_beta + 0.15
  /// Delta / u_d with model, else 0. Paper: off, 0, 0.
  static Config resolve(const CourseToHeadingParams& p, double Delta, RuleContext& rc);
  /// The resolved values as parameters (nothing auto).
  static CourseToHeadingParams params_of(const Config& c);

  /// beta_max: the guidance's bound of beta_hat (0: none), which also bounds beta_m.
  CourseToHeading(const Config& c, const ControllerContext& ctx, double beta_max);

  /// True when the correction acts.
  bool on() const { return c_.mode != Mode::off; }
  /// The sideslip taken.
  Mode mode() const { return c_.mode; }
  /// beta_m (rad) for the measurement m in the path frame f at path variable theta, with the
  /// side force b_v (N, model only); what advance() needs goes to `out`.
  double offset(const Measurement& m, const PathFrame& f, double theta, double side_force,
                Output& out) const;
  /// The low pass stepped over the period h with this period's beta_m (exact for a held input;
  /// the first call starts it there), and the steady turn's root kept for the next period.
  void advance(const Output& out) {
    s_.guess = out.guess;
    if (!filtered_) return;
    if (!s_.started) {
      s_.filtered = out.raw;
      s_.started = true;
    } else {  // first-order low pass, exact for a held input
      s_.filtered += filter_a_ * (out.raw - s_.filtered);
    }
  }
  /// The low-passed beta_m at the start of the period (rad).
  double filtered() const { return s_.filtered; }

  /// The state at its start: the low pass not started, no steady-turn root.
  void reset() { s_ = State{}; }
  /// True when the state is finite.
  bool finite() const { return all_finite(s_.filtered, s_.guess.v); }
  /// The correction's state.
  const State& state() const { return s_; }
  /// Sets the correction's state (a fault restores the state before the update).
  void set_state(const State& s) { s_ = s; }
  /// The resolved configuration.
  const Config& config() const { return c_; }

 private:
  Config c_;
  Path path_;                              // for the preview's curvature
  std::optional<double> fixed_curvature_;  // a line's or a circle's, everywhere
  VesselParams nominal_;                   // the nominal model of the steady turn
  ManeuveringTerms terms_;
  bool extra_ = false;        // terms_.extra_damping(), tested once
  double speed_floor_ = 0.0;  // |u| floor of beta_m: u_d / 2 (m/s)
  double beta_max_ = 0.0;
  double tan_beta_max_ = 0.0;  // model: tan(beta_max) (tan(1) when unbounded), once
  bool filtered_ = false;      // T_beta > 0
  double filter_a_ = 0.0;      // 1 - exp(-h / T_beta)
  State s_;
};

inline double CourseToHeading::offset(const Measurement& m, const PathFrame& f, double theta,
                                      double side_force, Output& out) const {
  const double u = std::max(std::abs(m.u), speed_floor_);
  if (c_.mode == Mode::model) {  // the steady turn's sway on the path's curvature
    // The curvature a preview time ahead (at the speed U): the low pass below delays the
    // compensation by about its time constant, and the preview takes that back on a path whose
    // curvature changes (a sine, a corner's ends).
    const double ahead = c_.preview_time * norm2(m.u, m.v) / f.path_speed;
    const double kappa = !(ahead > 0.0)     ? f.dgamma_dtheta / f.path_speed
                         : fixed_curvature_ ? *fixed_curvature_
                                            : curvature_at(path_, theta + ahead);
    const double v_max = u * tan_beta_max_;
    out.guess = s_.guess;
    const double v =
        steady_turn_sway_near(nominal_, terms_, u, kappa, v_max, side_force, out.guess, extra_);
    out.raw = u > 0.0 ? std::atan(v / u) : 0.0;
  } else {
    const double bm = std::atan(m.v / u);
    out.raw = beta_max_ > 0.0 ? clamp(bm, -beta_max_, beta_max_) : bm;
  }
  // Low-passed, the compensation removes the steady sideslip (a turn's, a current's) but not
  // the sway transient of the heading loop itself: on a hull whose sway answers the yaw rate
  // quickly (the Otter) the raw beta_m closes a fast loop psi -> v -> psi_d (docs/equations.md).
  return filtered_ && s_.started ? s_.filtered : out.raw;
}

}  // namespace coxswain
