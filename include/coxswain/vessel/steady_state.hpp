#pragma once
// Steady states of the 3-DOF model of eqs. (3)-(5): the inputs that hold a surge speed on a
// straight line or on a turn of given curvature, the sway and sideslip of that turn, and the check
// of such a demand against the actuator limits. The field battery's feasibility check
// (docs/field.md, "Feasibility") is built from these; scenario warnings may use them too.
#include <string>
#include <vector>

#include "coxswain/core/math.hpp"
#include "coxswain/core/types.hpp"
#include "coxswain/vessel/maneuvering_model.hpp"
#include "coxswain/vessel/thrusters.hpp"
#include "coxswain/vessel/vessel_model.hpp"

namespace coxswain {

/// The largest sideslip a steady turn is searched at (80 degrees, rad): beyond it the craft
/// moves sideways rather than along its heading, and no feasibility check would accept it.
inline constexpr double kSteadyTurnMaxSideslip = 80.0 * kPi / 180.0;

/// A steady turn: constant body velocities (u, v, r) with r = kappa U, U = sqrt(u^2 + v^2), so
/// that the vessel runs along a circle of curvature kappa at surge speed u.
struct SteadyTurn {
  bool exists = false;  ///< false: the sway balance has no solution (|sin beta| >= 1)
  double u = 0.0;       ///< surge velocity (m/s)
  double v = 0.0;       ///< sway velocity (m/s)
  double r = 0.0;       ///< yaw rate (rad/s), the sign of kappa
  double beta = 0.0;    ///< sideslip atan2(v, u) (rad)
  double tau_u = 0.0;   ///< surge force that holds the turn (N)
  double tau_r = 0.0;   ///< yaw moment that holds the turn (N m)
  double roll = 0.0;    ///< heel angle of the turn (rad; 6-DOF models only, else 0)
};

/// The steady turn of the plant (nominal parameters `p` with the deviation `dev` of Remark 1) at
/// surge speed u >= 0 on a path of signed curvature kappa (1/m; > 0 turns clockwise, to
/// starboard; 0 is a straight line), without disturbance. With every acceleration of eq. (4)
/// zero:
///   sway   0 = -m11 u r - d22 v          ->  v = -m11 u r / d22, and with r = kappa U:
///                                            sin(beta) = v / U = -m11 kappa u / d22
///   surge  tau_u = (1 + k_u) (d11 u - m22 v r)
///   yaw    tau_r = (1 + k_r) (d33 r - (m11 - m22) u v)
/// (the deviation scales f of eq. (5), and f_v = 0 holds whatever k_v is).
SteadyTurn steady_turn(const VesselParams& p, double u, double kappa,
                       const ModelDeviation& dev = {});

/// The surge force that holds speed u on a straight line: (1 + k_u) d11 u (eq. 4 with
/// du/dt = v = r = 0).
double steady_surge_thrust(const VesselParams& p, double u, const ModelDeviation& dev = {});

/// The same for the general 3-DOF model (maneuvering_model.hpp): with every acceleration of
/// M nu' = M (1 + k) f + tau zero and no sway input, the sway balance
///   g(v) = (1 + k_v) f_v + (m23 / m22) (1 + k_r) f_r = 0,   f = f(u, v, r = kappa U)
/// is solved for v (the root nearest v = 0, by a scan over sideslips up to 80 degrees and
/// bisection to the last bit), then tau_r = -(1 + k_r) f_r det(M_vr) / m22 and
/// tau_u = -(1 + k_u) m11 f_u. exists = false when g has no root there. For diagonal() terms
/// this is steady_turn(p, u, kappa, dev), the closed form.
SteadyTurn steady_turn(const VesselParams& p, const ManeuveringTerms& t, double u, double kappa,
                       const ModelDeviation& dev = {});

/// The sway v of the general model's steady turn (the g(v) = 0 of steady_turn() above, no
/// deviation) at surge speed u on curvature kappa under a constant side force b_v (N) besides,
/// g(v) + b_v / m22 = 0; cheap enough for a control period: the root between 0 and +-v_max on
/// the side g(0) points to, by regula falsi (Illinois) to 1e-10 v_max in at most `iterations`
/// steps (g decreases with v wherever the sway damping outweighs the turn's growth with U). When g
/// keeps its sign up to v_max, +-v_max: the turn needs more sideslip than the caller allows. For
/// diagonal terms, b_v = 0 and small sideslip this is -m11 u r / d22, the closed form's v.
double steady_turn_sway(const VesselParams& p, const ManeuveringTerms& t, double u, double kappa,
                        double v_max, double side_force = 0.0, int iterations = 30);

/// The step, as a fraction of v_max, under which steady_turn_sway_near() takes a Newton step on a
/// known slope as the root without evaluating the balance again: a step s on a slope off by a
/// relative error e leaves about s e (within 1e-4 rad of sideslip for a slope off by 2x).
inline constexpr double kSwayStepTolerance = 1e-4;

/// The last root and the balance's slope there, for steady_turn_sway_near().
struct SwayGuess {
  double v = 0.0;      ///< m/s
  double slope = 0.0;  ///< dg/dv (N s/m); 0: unknown
  /// Equal when every state is equal (root and slope).
  bool operator==(const SwayGuess&) const = default;
};

/// The same root found from the last period's (`guess`, updated): a Newton step on the known
/// slope, then secant steps, each on the slope just measured, until a step is under
/// kSwayStepTolerance v_max (one evaluation while the turn changes slowly); steady_turn_sway()
/// when they do not converge within [-v_max, v_max].
double steady_turn_sway_near(const VesselParams& p, const ManeuveringTerms& t, double u,
                             double kappa, double v_max, double side_force, SwayGuess& guess);

/// The sway row's balance of a steady turn without deviation, n_v(u, v, kappa U) + b_v: the
/// root of g(v) = n_v / m22 (the m23 terms of f_v and f_r cancel) with the side force besides.
struct HeldTurnBalance {
  /// The balance of the turn of curvature kappa at surge speed u under side_force (N); extra:
  /// t.extra_damping(), tested once.
  HeldTurnBalance(const VesselParams& p_, const ManeuveringTerms& t_, double u_, double kappa_,
                  double side_force_, bool extra_)
      : p(p_), t(t_), u(u_), kappa(kappa_), side_force(side_force_), extra(extra_) {}
  /// g(v) (N).
  double operator()(double v) const {
    return sway_numerator(p, t, u, v, kappa * std::sqrt(u * u + v * v), extra) + side_force;
  }
  const VesselParams& p;      ///< the nominal model
  const ManeuveringTerms& t;  ///< its coupled and nonlinear terms
  double u;                   ///< surge speed (m/s)
  double kappa;               ///< curvature (1/m)
  double side_force;          ///< b_v (N)
  bool extra;                 ///< t.extra_damping()
};

/// steady_turn_sway_near() without a usable guess: steady_turn_sway()'s search, and the slope at
/// the root for the next period.
double steady_turn_sway_search(const HeldTurnBalance& g, double v_max, SwayGuess& guess);

/// steady_turn_sway_near() past its Newton step: the secant steps from the root guess a with
/// g(a) = ga, then the search. Inline: in a turn that changes, a third of the periods take one
/// secant step, which then costs no call.
inline double steady_turn_sway_secant(const HeldTurnBalance& g, double a, double ga, double v_max,
                                      SwayGuess& guess) {
  // A step under the Newton step's tolerance is taken as the root, as in
  // steady_turn_sway_near(): on the secant's slope, measured this period over the last step, it
  // leaves an error of that step times the slope's relative error (about the curvature of g
  // over that step), far below the stale slope's the Newton step accepts.
  const double tolerance = kSwayStepTolerance * v_max;
  double slope = guess.slope;
  // Secant steps, the first on the last slope (a small one when it is unknown).
  double b = slope < 0.0 ? a - ga / slope : a + (a >= 0.0 ? -1e-3 : 1e-3) * v_max;
  for (int i = 0; i < 4 && std::abs(b) <= v_max; ++i) {
    if (std::abs(b - a) <= tolerance) {
      guess = {b, slope};
      return b;
    }
    const double gb = g(b);
    if (gb == ga) break;
    slope = (gb - ga) / (b - a);
    if (!(slope < 0.0)) break;  // not where g falls: leave it to the bracketing search
    if (gb == 0.0) {
      guess = {b, slope};
      return b;
    }
    a = b;
    ga = gb;
    b = a - ga / slope;
  }
  return steady_turn_sway_search(g, v_max, guess);
}

/// The same with `extra` = t.extra_damping() given (a controller tests it once, not each period).
/// Inline: the Newton step on the last slope, the common case from period to period, costs no
/// call.
inline double steady_turn_sway_near(const VesselParams& p, const ManeuveringTerms& t, double u,
                                    double kappa, double v_max, double side_force, SwayGuess& guess,
                                    bool extra) {
  const HeldTurnBalance g{p, t, u, kappa, side_force, extra};
  if (!(std::isfinite(guess.v) && std::abs(guess.v) <= v_max && v_max > 0.0))
    return steady_turn_sway_search(g, v_max, guess);
  const double a = guess.v, ga = g(a), slope = guess.slope;
  // A Newton step of s on the last slope leaves an error of about s times the slope's relative
  // error: a step under kSwayStepTolerance v_max is taken without evaluating g again (the slope
  // kept), the common case from period to period.
  if (slope < 0.0 && std::abs(ga / slope) <= kSwayStepTolerance * v_max) {
    guess.v = a - ga / slope;
    return guess.v;
  }
  return steady_turn_sway_secant(g, a, ga, v_max, guess);
}

/// What following a path at surge speed u costs in steady state, in the worst case over the
/// path: the steady turn at its largest curvature plus the largest disturbance on each axis.
struct SteadyDemand {
  SteadyTurn turn;        ///< at the largest curvature (exists = false: no steady turn)
  double tau_u = 0.0;     ///< turn.tau_u + bound of b_u (N)
  double tau_r = 0.0;     ///< |turn.tau_r| + bound of b_r (N m)
  double sideslip = 0.0;  ///< |turn.beta| + atan(bound of b_v / (d22 u)) (rad): the steady sway of
                          ///< the largest side force added to that of the turn
};

/// The demand of following a path of largest |curvature| kappa_max at surge speed u > 0 under a
/// disturbance whose components never exceed `disturbance_bound` (N, N, N m; >= 0).
SteadyDemand steady_demand(const VesselParams& p, const ModelDeviation& dev, double u,
                           double kappa_max, const BodyForce& disturbance_bound);

/// The demand of a steady turn `turn` already solved (any model) plus the disturbance bound;
/// the sideslip of the side force taken on the linear sway damping d22 of `p` (the model's
/// slope at v = 0: an upper bound for damping that grows with |v|).
SteadyDemand demand_of(const SteadyTurn& turn, const VesselParams& p, double u,
                       const BodyForce& disturbance_bound);

/// The thresholds of a feasibility check.
struct FeasibilityThresholds {
  double thrust_fraction = 0.8;  ///< share of the limit the steady inputs may use
  double max_sideslip = 0.35;    ///< rad: Assumption 3's small sideslip (docs/field.md)
};

/// Why `demand` does not fit `limits` (one sentence per shortfall, with the numbers); empty when
/// it fits: the steady surge force within thrust_fraction of tau_u_max, the steady yaw moment
/// within thrust_fraction of the smaller of |tau_r_min| and tau_r_max (a path may turn either
/// way), the sideslip within max_sideslip, and a steady turn that exists.
std::vector<std::string> steady_shortfalls(const SteadyDemand& demand, const ActuatorLimits& limits,
                                           const FeasibilityThresholds& thresholds = {});

/// The same for twin propellers (thrusters.hpp): the demand's worst corner, T = tau_u / 2 +-
/// tau_r / (2 l), within thrust_fraction of each propeller's [T_min, T_max] (the achievable set
/// shrunk by that fraction, not its bounding box), and the sideslip and existence as above.
std::vector<std::string> steady_shortfalls(const SteadyDemand& demand,
                                           const TwinThrusters& thrusters,
                                           const FeasibilityThresholds& thresholds = {});

}  // namespace coxswain
