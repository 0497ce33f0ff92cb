// The robust profile on a hull whose course first answers a turn the wrong way (docs/equations.md,
// "Wrong-way course"): the course response against the full CyberShip II's own sway dynamics, the
// steady-turn sway the compensation uses against the general steady turn, the gain rules, the
// compensation in the guidance, and the limit cycle the measured sideslip closes on that hull.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "coxswain/control/aftc.hpp"
#include "coxswain/experiment/run.hpp"
#include "coxswain/guidance/ialos.hpp"
#include "coxswain/scenario/scenario.hpp"
#include "coxswain/sim/closed_loop.hpp"
#include "coxswain/vessel/steady_state.hpp"
#include "coxswain/vessel/vessel_presets.hpp"

using namespace coxswain;

namespace {

const VesselPreset& preset(const char* name) {
  static const VesselPreset cs2 = *find_vessel_preset("cybership2");
  static const VesselPreset diag = *find_vessel_preset("cybership2-diagonal");
  static const VesselPreset usv = *find_vessel_preset("paper-usv");
  const std::string n = name;
  return n == "cybership2" ? cs2 : (n == "paper-usv" ? usv : diag);
}

/// What scenario.cpp's controller_context() gives a controller of this preset at speed u_d.
ControllerContext context_of(const VesselPreset& v, double u_d, Path path = StraightLine{}) {
  ControllerContext ctx;
  ctx.path = path;
  ctx.nominal = nominal_diagonal(v.params, v.terms, v.nominal_speed);
  ctx.nominal_terms = v.terms;
  ctx.limits = v.limits;
  ctx.vessel_length = v.length;
  ctx.u_d = u_d;
  return ctx;
}

/// The sway row of the full model with the yaw rate prescribed, w = m22 v + m23 r, w' = n_v:
/// the sway a heading step leaves behind, integrated by RK4 at surge speed u (no sway input).
double sway_after(const VesselPreset& cs, double u, double v0, double r, double T) {
  const VesselParams& p = cs.params;
  const ManeuveringTerms& t = cs.terms;
  const auto n_v = [&](double v) {
    const NominalAccel f = maneuvering_accel(p, t, u, v, r);
    return p.m22 * f.f_v + t.m23 * f.f_r;
  };
  const int n = 20000;
  const double h = T / n;
  double w = p.m22 * v0 + t.m23 * r;
  const auto v_of = [&](double w_) { return (w_ - t.m23 * r) / p.m22; };
  for (int i = 0; i < n; ++i) {
    const double k1 = n_v(v_of(w)), k2 = n_v(v_of(w + 0.5 * h * k1));
    const double k3 = n_v(v_of(w + 0.5 * h * k2)), k4 = n_v(v_of(w + h * k3));
    w += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return v_of(w);
}

}  // namespace

TEST(WrongWayCourse, ResponseMatchesTheHandValues) {
  // CyberShip II at 0.3 m/s: rho = (25.8 * 0.3 + 7.25) / (33.8 * 0.3) = 14.99 / 10.14 = 1.4783,
  // a = 0.88965 / 33.8 = 0.026321 1/s, z = a / (rho - 1) = 0.05503 rad/s.
  const VesselPreset& cs = preset("cybership2");
  const ControllerContext ctx = context_of(cs, 0.3);
  const CourseResponse c = course_response(ctx.nominal, ctx.nominal_terms, 0.3);
  EXPECT_NEAR(c.wrong_way, (25.8 * 0.3 + 7.25) / (33.8 * 0.3), 1e-12);
  EXPECT_NEAR(c.zero, 0.88965 / 33.8 / ((25.8 * 0.3 + 7.25) / (33.8 * 0.3) - 1.0), 1e-12);
  EXPECT_NEAR(c.zero, 0.05503, 1e-5);
  // Diagonal hulls: rho = m11 / m22 < 1, minimum phase.
  for (const char* name : {"paper-usv", "cybership2-diagonal"}) {
    const VesselPreset& v = preset(name);
    const CourseResponse d = course_response(v.params, v.terms, v.nominal_speed);
    EXPECT_DOUBLE_EQ(d.wrong_way, v.params.m11 / v.params.m22) << name;
    EXPECT_EQ(d.zero, 0.0) << name;
  }
}

TEST(WrongWayCourse, TheFullCyberShipIIsCourseFirstTurnsTheWrongWay) {
  // A heading step of 1 mrad in 0.05 s (yaw rate 0.02 rad/s) on the full model's own sway row,
  // quadratic and cross terms included: the sway it leaves gives the course change
  // dpsi + v / u = (1 - rho) dpsi (about -0.48 mrad: the wrong way), which then decays at
  // a = d22 / m22 (the quadratic terms are negligible at this sway).
  const VesselPreset& cs = preset("cybership2");
  const double u = 0.3, dpsi = 1e-3, tau = 0.05;
  const CourseResponse c = course_response(cs.params, cs.terms, u);
  const double v1 = sway_after(cs, u, 0.0, dpsi / tau, tau);
  // r back to 0: sway_after rebuilds w from v with the new r, so both m23 r jumps (in, out of
  // the step) are left out, and they cancel.
  const double v_step = v1;
  const double course = dpsi + v_step / u;
  EXPECT_NEAR(course / dpsi, 1.0 - c.wrong_way, 0.01);
  EXPECT_LT(course, 0.0);
  const double later = sway_after(cs, u, v_step, 0.0, 10.0);
  EXPECT_NEAR(later / v_step, std::exp(-cs.params.d22 / cs.params.m22 * 10.0), 0.01);
}

TEST(WrongWayCourse, TurnSwayIsTheGeneralSteadyTurns) {
  const VesselPreset& cs = preset("cybership2");
  const double u = 0.3, v_max = u * std::tan(1.0);
  for (const double kappa : {1.0 / 50.0, -1.0 / 20.0, 1.0 / 8.0}) {
    const SteadyTurn t = steady_turn(cs.params, cs.terms, u, kappa);
    ASSERT_TRUE(t.exists);
    EXPECT_NEAR(steady_turn_sway(cs.params, cs.terms, u, kappa, v_max), t.v, 1e-9) << kappa;
  }
  // A side force besides: the sway row's balance n_v + b = 0 at r = kappa U.
  for (const double b : {0.05, -0.02}) {
    const double kappa = 1.0 / 30.0;
    const double v = steady_turn_sway(cs.params, cs.terms, u, kappa, v_max, b, 60);
    const NominalAccel f = maneuvering_accel(cs.params, cs.terms, u, v, kappa * std::hypot(u, v));
    EXPECT_NEAR(cs.params.m22 * f.f_v + cs.terms.m23 * f.f_r + b, 0.0, 1e-12) << b;
  }
  // Straight, no force: no sway. A force too large for the allowed sideslip: the bound.
  EXPECT_EQ(steady_turn_sway(cs.params, cs.terms, u, 0.0, v_max), 0.0);
  EXPECT_EQ(steady_turn_sway(cs.params, cs.terms, u, 0.0, 0.01, 1.0), 0.01);
  EXPECT_EQ(steady_turn_sway(cs.params, cs.terms, u, 0.0, 0.01, -1.0), -0.01);
  // Diagonal terms: the closed form's sway.
  const VesselPreset& d = preset("cybership2-diagonal");
  const SteadyTurn t = steady_turn(d.params, u, 1.0 / 40.0);
  EXPECT_NEAR(steady_turn_sway(d.params, d.terms, u, 1.0 / 40.0, v_max), t.v, 1e-9);
}

TEST(WrongWayCourse, TurnSwayFromTheLastPeriodsRootIsTheSameRoot) {
  // The per-period form: from a cold guess it takes the full search's root (to its 1e-10 v_max);
  // from the last root, while the turn changes slowly, it stays on the root the full search
  // finds to within 1e-4 rad of sideslip (the bound its one-step acceptance is sized for), over
  // a slow sweep of curvature through 0 and of side force; a guess outside [-v_max, v_max]
  // falls back to the search.
  const VesselPreset& cs = preset("cybership2");
  const double u = 0.3, v_max = u * std::tan(0.5);
  SwayGuess g;
  const double cold = steady_turn_sway_near(cs.params, cs.terms, u, 1.0 / 25.0, v_max, 0.0, g);
  EXPECT_NEAR(cold, steady_turn_sway(cs.params, cs.terms, u, 1.0 / 25.0, v_max), 1e-10 * v_max);
  EXPECT_EQ(g.v, cold);
  // After the full search the guess keeps the balance's slope at the root (so that the next
  // period takes its Newton step instead of searching again): d/dv (n_v + b) by a central
  // difference, within 1e-4 relative.
  const auto balance = [&](double v) {
    return sway_numerator(cs.params, cs.terms, u, v, std::hypot(u, v) / 25.0);
  };
  const double dv = 1e-7;
  const double slope = (balance(cold + dv) - balance(cold - dv)) / (2.0 * dv);
  ASSERT_LT(slope, 0.0);
  EXPECT_NEAR(g.slope, slope, 1e-4 * std::abs(slope));
  double worst = 0.0;
  for (int k = 0; k <= 20000; ++k) {  // 200 s at h = 0.01: a corner's worth of change
    const double kappa = 1.0 / 25.0 * std::cos(2e-4 * k), b = 0.02 * std::sin(1e-4 * k);
    const double v = steady_turn_sway_near(cs.params, cs.terms, u, kappa, v_max, b, g);
    const double ref = steady_turn_sway(cs.params, cs.terms, u, kappa, v_max, b);
    worst = std::max(worst, std::abs(std::atan(v / u) - std::atan(ref / u)));
  }
  EXPECT_LT(worst, 1e-4);
  // A turn whose root lies just beyond v_max: +-v_max every period, never beyond (the Newton
  // step from the bound, on the slope kept after the search, points outward).
  const double root = steady_turn_sway(cs.params, cs.terms, 0.15, 1.0 / 25.0, 1.0);
  const double v_tight = 0.99999 * std::abs(root);
  SwayGuess at_bound;
  for (int k = 0; k < 4; ++k) {
    const double v =
        steady_turn_sway_near(cs.params, cs.terms, 0.15, 1.0 / 25.0, v_tight, 0.0, at_bound);
    EXPECT_EQ(std::abs(v), v_tight) << k;
  }
  SwayGuess outside{2.0 * v_max, -1.0};
  EXPECT_NEAR(steady_turn_sway_near(cs.params, cs.terms, u, 1.0 / 25.0, v_max, 0.0, outside), cold,
              1e-10 * v_max);
}

TEST(WrongWayCourse, CurvatureAtIsTheEvaluatedPointsCurvature) {
  const std::vector<Path> paths = {
      StraightLine{1.0, 2.0, 0.3}, CirclePath{0.0, 0.0, 25.0, 0.4, true},
      CirclePath{0.0, 0.0, 40.0, 0.0, false}, SineCurve{20.0, 20.0},
      PolylinePath({{0.0, 0.0}, {60.0, 0.0}, {60.0, 60.0}, {0.0, 90.0}}, 20.0)};
  for (const Path& p : paths)
    for (double theta = -5.0; theta < 150.0; theta += 0.37)
      EXPECT_NEAR(curvature_at(p, theta), curvature(evaluate(p, theta)), 1e-12)
          << path_type_name(p) << " " << theta;
}

TEST(WrongWayCourse, RobustRulesSlowTheGuidanceBelowTheZero) {
  const VesselPreset& cs = preset("cybership2");
  for (const double u_d : {0.15, 0.3, 0.45}) {
    const ControllerContext ctx = context_of(cs, u_d);
    const AftcConfig p = resolve_aftc_params(AftcParams{}, ctx);
    const double Delta = p.law.Delta;
    const double z = course_response(ctx.nominal, ctx.nominal_terms, u_d).zero;
    ASSERT_GT(z, 0.0);
    EXPECT_DOUBLE_EQ(Delta, 3.0 * u_d / z) << u_d;  // above 2.5 L and 4 u_d m33 / d33 here
    EXPECT_EQ(p.course_to_heading.mode, CourseToHeading::Mode::model);
    EXPECT_DOUBLE_EQ(p.course_to_heading.filter_time, 0.2 * Delta / u_d);
    EXPECT_DOUBLE_EQ(p.course_to_heading.preview_time,
                     p.course_to_heading.filter_time + 0.15 * Delta / u_d);
    // The side-force shaping's averages over 1 / z ("Side-force shaping"); none in the paper's.
    EXPECT_DOUBLE_EQ(p.side_force.frequency_time, 1.0 / z) << u_d;
    EXPECT_EQ(resolve_aftc_params(AftcParams::paper(), ctx).side_force.frequency_time, 0.0);
    // With noisy measurements no shaping unless given; the rest of the channel is unchanged.
    ControllerContext noisy = ctx;
    noisy.measurement_noise.position = 0.001;
    const AftcConfig n = resolve_aftc_params(AftcParams{}, noisy);
    EXPECT_EQ(n.side_force.frequency_time, 0.0) << u_d;
    EXPECT_EQ(n.side_force.filter_time, p.side_force.filter_time) << u_d;
    EXPECT_EQ(n.law.Delta, Delta) << u_d;
    AftcParams given;
    given.side_force.side_force_frequency_time = 30.0;
    EXPECT_EQ(resolve_aftc_params(given, noisy).side_force.frequency_time, 30.0) << u_d;
    // r_d_max: the rate whose steady turn of the nominal model slips 0.5 rad (below 2 u_d / L
    // and 0.8 tau_r / d33 for this hull), found on the general model's own steady turn.
    const double U = u_d / std::cos(0.5);
    const double r_d_max = p.virtual_rate_bound.r_d_max;
    const SteadyTurn t = steady_turn(ctx.nominal, ctx.nominal_terms, u_d, r_d_max / U);
    ASSERT_TRUE(t.exists);
    EXPECT_NEAR(std::abs(t.beta), 0.5, 1e-6) << u_d;
    EXPECT_LT(r_d_max, 2.0 * u_d / cs.length);
  }
  // The diagonal CyberShip II: the minimum-phase rules, unchanged.
  const VesselPreset& d = preset("cybership2-diagonal");
  const ControllerContext ctx = context_of(d, 0.2);
  const AftcConfig p = resolve_aftc_params(AftcParams{}, ctx);
  EXPECT_EQ(p.course_to_heading.mode, CourseToHeading::Mode::measured);
  EXPECT_EQ(p.course_to_heading.preview_time, 0.0);
  EXPECT_EQ(p.side_force.filter_time, 0.0);
  EXPECT_EQ(p.side_force.frequency_time, 0.0);
  EXPECT_DOUBLE_EQ(p.course_to_heading.filter_time, 0.1 * p.law.Delta / 0.2);
  EXPECT_DOUBLE_EQ(p.virtual_rate_bound.r_d_max,
                   std::min({0.8 * 1.5 / d.params.d33, 2.0 * 0.2 / d.length,
                             std::tan(0.5) * d.params.d22 / d.params.m11}));
}

TEST(WrongWayCourse, ModelCompensationIsTheSteadyTurnsSideslipAhead) {
  // On a circle of radius 25 m, on the path and along it: psi_d = gamma_p - atan(v / u) with v
  // the steady turn's sway (no filter, beta_hat = 0, y_e = 0), whatever the measured sway; a side
  // force moves it as steady_turn_sway says. With a preview the curvature is read ahead: on a
  // line ending in a fillet, a start 10 m before the fillet sees it with a preview of 10 m / U.
  const VesselPreset& cs = preset("cybership2");
  const VesselParams M = nominal_diagonal(cs.params, cs.terms, cs.nominal_speed);
  const IalosParams ip{10.0, 0.01, 10.0, 0.5};
  // The model's compensation, unfiltered, with the speed floor 0.15 m/s (u_d = 0.3 m/s).
  const auto course = [&](const Path& path, double preview) {
    ControllerContext ctx = context_of(cs, 0.3, path);
    return CourseToHeading({CourseToHeading::Mode::model, 0.0, preview}, ctx, ip.beta_max);
  };
  // psi_d of the guidance g with the correction of c under the side force b.
  const auto heading = [](const Ialos& g, const CourseToHeading& c, const Measurement& m,
                          double b) {
    CourseToHeading::Output out;
    const PathFrame f = g.frame(m);
    return g.evaluate(m, f, c.offset(m, f, g.state().theta, b, out));
  };
  const double R = 25.0, u = 0.3;
  const CirclePath circle{0.0, 0.0, R, 0.0, true};
  Ialos g(circle, ip);
  const CourseToHeading on_circle = course(circle, 0.0);
  g.reset(0.0, 0.0, 0.0);
  const PathPoint p0 = evaluate(Path{circle}, 0.0);
  const double gamma = std::atan2(p0.dy, p0.dx);
  const double kappa = curvature(p0);
  for (const double b : {0.0, 0.03}) {
    const Measurement m{0.0, p0.x, p0.y, gamma, u, 0.07, 0.01};
    const IalosOutput o = heading(g, on_circle, m, b);
    const double v = steady_turn_sway(M, cs.terms, u, kappa, u * std::tan(0.5), b);
    EXPECT_NEAR(o.y_e, 0.0, 1e-9);
    EXPECT_NEAR(wrap_to_pi(o.psi_d - gamma), -std::atan(v / u), 1e-12) << b;
  }
  // Preview: a polyline, 60 m north then east with a 20 m fillet; 10 m before the fillet.
  const PolylinePath corner({{0.0, 0.0}, {60.0, 0.0}, {60.0, 60.0}}, 20.0);
  ASSERT_NEAR(corner.corners()[0].s_in, 40.0, 1e-12);  // 60 - 20 tan(45 deg)
  ASSERT_EQ(corner.corners()[0].radius, 20.0);
  Ialos ahead(corner, ip);
  ahead.reset(30.0, 0.0, 0.0);
  const Measurement m{0.0, 30.0, 0.0, 0.0, u, 0.0, 0.0};
  const IalosOutput o = heading(ahead, course(corner, 12.0 / u), m, 0.0);  // 2 m into the fillet
  const double v = steady_turn_sway(M, cs.terms, u, 1.0 / 20.0, u * std::tan(0.5));
  EXPECT_NEAR(wrap_to_pi(o.psi_d - o.gamma_p), -std::atan(v / u), 1e-9);
  Ialos here(corner, ip);
  here.reset(30.0, 0.0, 0.0);
  // no curvature under the vessel
  EXPECT_NEAR(heading(here, course(corner, 0.0), m, 0.0).psi_d, 0.0, 1e-12);
}

TEST(WrongWayCourse, ShortSideslipFilterFollowsTheSinesTurns) {
  // The full CyberShip II (10 % deviation, no disturbance) on the paper's sine from its crest,
  // on the path at u_d: the compensation's low pass flattens each turn's sideslip (about 0.18 rad
  // at 0.15 m/s) by T_beta^2 / 2 beta'' beyond the delay its preview takes back. The longer
  // low pass T_beta = 0.3 Delta / u_d with the curvature 1.5 T_beta ahead leaves 0.139 m of tail
  // RMS(y_e) at 0.3 m/s over 900 s and 0.145 m at 0.15 m/s over 2000 s; the default T_beta =
  // 0.2 Delta / u_d with the same lead beyond it (0.15 Delta / u_d) 0.079 and 0.077 m
  // (docs/equations.md, "Wrong-way course", (4)-(5)).
  const auto run = [](double u_d, double T, bool longer_filter) {
    const VesselPreset& cs = preset("cybership2");
    const ControllerContext ctx = context_of(cs, u_d, SineCurve{20.0, 20.0});
    const double T_beta = 0.3 * resolve_aftc_params(AftcParams{}, ctx).law.Delta / u_d;
    const std::string keys = longer_filter
                                 ? "sideslip_filter_time: " + std::to_string(T_beta) +
                                       ", sideslip_preview_time: " + std::to_string(1.5 * T_beta)
                                 : "";
    const std::string u = std::to_string(u_d);
    return run_scenario(
        load_scenario_text(
            "duration: " + std::to_string(T) +
                "\npath: {type: sine, amplitude: 20, wavelength: 20}\n"
                "vessel: {preset: cybership2, deviation: {k_u: 0.1, k_v: 0.1, k_r: 0.1}}\n"
                "initial_state: {x: 51.41592653589793, y: 31.41592653589793, psi_deg: 45, u: " +
                u + "}\ncontroller: {type: aftc, u_d: " + u + ", aftc: {" + keys +
                "}}\noutput: {record_every: 10, lyapunov: false}\n",
            "cs2-sine"),
        "aftc");
  };
  for (const auto& [u_d, T] : {std::pair{0.3, 900.0}, std::pair{0.15, 2000.0}}) {
    const RunArtifacts shipped = run(u_d, T, false), longer = run(u_d, T, true);
    ASSERT_EQ(shipped.result.status, RunStatus::ok);
    ASSERT_EQ(longer.result.status, RunStatus::ok);
    EXPECT_LT(shipped.result.metrics.rms_ye_tail, 0.09) << u_d;  // the battery's bound is 0.1 m
    EXPECT_GT(longer.result.metrics.rms_ye_tail, 0.12) << u_d;
    EXPECT_LT(shipped.result.metrics.tv_tau_r, 1.1 * longer.result.metrics.tv_tau_r) << u_d;
  }
}

TEST(WrongWayCourse, MeasuredSideslipLimitCyclesWhereTheModelsDoesNot) {
  // The full CyberShip II (10 % deviation) at 0.15 m/s, 10 m off a line, heading 45 degrees
  // away: the measured sideslip, even low-passed over 0.9 / z, feeds the wrong-way sway back
  // into psi_d and the run ends in a cycle of about half a metre; the model's compensation
  // converges with smooth inputs. The look-ahead of the minimum-phase rule (3.14 m, the old
  // default) with the model's compensation cycles too: the guidance is faster than the zero.
  const auto run = [](const std::string& keys) {
    return run_scenario(
        load_scenario_text(
            "duration: 900\npath: {type: straight}\n"
            "vessel: {preset: cybership2, deviation: {k_u: 0.1, k_v: 0.1, k_r: 0.1}}\n"
            "initial_state: {x: 0, y: 10, psi_deg: -45}\n"
            "controller: {type: aftc, u_d: 0.15, aftc: {" +
                keys + "}}\noutput: {record_every: 10, lyapunov: false}\n",
            "cs2-line"),
        "aftc");
  };
  const RunArtifacts model = run(""), measured = run("sideslip_compensation: on");
  const RunArtifacts fast = run("Delta: 3.1375");
  EXPECT_EQ(model.result.status, RunStatus::ok);
  EXPECT_LT(model.result.metrics.rms_ye_tail, 0.05);
  EXPECT_LT(model.result.metrics.tv_tau_r, 10.0);
  EXPECT_GT(measured.result.metrics.rms_ye_tail, 0.3);
  EXPECT_GT(fast.result.metrics.rms_ye_tail, 0.2);
}

TEST(WrongWayCourse, SideForceEstimateIsTheExternalSwayForce) {
  // The full CyberShip II without deviation, on its line at 0.3 m/s under a constant sway force
  // of 0.03 N: once the loop has settled, the FCDO's lumped sway force less the nominal model's
  // coupled terms (plus m23 r') is that force, which the compensation then holds the course
  // against; y_e is left below a centimetre.
  const Scenario s = load_scenario_text(
      "duration: 600\npath: {type: straight}\nvessel: {preset: cybership2}\n"
      "environment: {disturbance: {v: {constant: 0.03}}}\n"
      "initial_state: {x: 0, y: 0, psi_deg: 0, u: 0.3}\ncontroller: {type: aftc, u_d: 0.3}\n",
      "cs2-side-force");
  ASSERT_EQ(s.truth.disturbance.v.constant, 0.03);
  AftcController c(controller_context(s), s.controller.aftc);
  ASSERT_EQ(c.config().course_to_heading.mode, CourseToHeading::Mode::model);
  const RunResult r = simulate(s.loop, s.truth, s.initial, c, nullptr);
  ASSERT_EQ(r.status, RunStatus::ok);
  EXPECT_NEAR(c.last_step().units.side_force_estimate, 0.03, 1e-3);
  // The side-force filter passes a constant force unchanged: its lead term has settled to 0.
  EXPECT_GT(c.config().side_force.filter_time, 0.0);
  EXPECT_NEAR(c.last_step().units.side_force, c.last_step().units.side_force_estimate, 1e-4);
  EXPECT_LT(r.metrics.max_abs_ye_tail, 0.01);
}

TEST(WrongWayCourse, SideForceFilterRuleIsTheHeadingLoopsNaturalFrequency) {
  // tau = 2.5 / omega_h, omega_h^2 = (c + k_r k_psi) / m33 from psi_tilde's closed loop: about
  // 0.6 rad/s on the full CyberShip II at every battery speed (the cross term c = 1 dominates
  // k_r k_psi = 0.004-0.1), so about 4 s; the paper profile has none.
  const VesselPreset& cs = preset("cybership2");
  for (const double u_d : {0.15, 0.3, 0.45}) {
    const ControllerContext ctx = context_of(cs, u_d);
    const AftcConfig c = resolve_aftc_params(AftcParams{}, ctx);
    const AftcLawConfig& p = c.law;
    const double omega_h = std::sqrt((p.heading_cross_weight + p.k_r * p.k_psi) / ctx.nominal.m33);
    EXPECT_DOUBLE_EQ(c.side_force.filter_time, 2.5 / omega_h) << u_d;
    EXPECT_GT(c.side_force.filter_time, 3.8) << u_d;
    EXPECT_LT(c.side_force.filter_time, 4.2) << u_d;
    EXPECT_EQ(resolve_aftc_params(AftcParams::paper(), ctx).side_force.filter_time, 0.0);
  }
}

namespace {

/// The full CyberShip II at u_d under the sway force `sway` (a disturbance axis's YAML), starting
/// at u_d on the path (a line, or `path` from `start`), with `keys` in the AFTC section and the
/// plant's deviation `dev` on every axis, for 1500 s.
RunArtifacts sway_run(double u_d, const std::string& sway, const std::string& keys, double dev,
                      const std::string& path = "{type: straight}",
                      const std::string& start = "x: 0, y: 0, psi_deg: 0") {
  const std::string d = std::to_string(dev), u = std::to_string(u_d);
  return run_scenario(
      load_scenario_text(
          "duration: 1500\npath: " + path +
              "\n"
              "vessel: {preset: cybership2, deviation: {k_u: " +
              d + ", k_v: " + d + ", k_r: " + d + "}}\nenvironment: {disturbance: {v: {" + sway +
              "}}}\ninitial_state: {" + start + ", u: " + u + "}\ncontroller: {type: aftc, u_d: " +
              u + ", aftc: {" + keys + "}}\noutput: {record_every: 100, lyapunov: false}\n",
          "cs2-sway-force"),
      "aftc");
}

/// The same under a sway force of 0.01 N at omega (the paper's strong one on this hull's scale,
/// eq. 95).
RunArtifacts sway_force_run(double u_d, double omega, const std::string& keys, double dev = 0.1) {
  return sway_run(u_d, "terms: [{amplitude: 0.01, omega: " + std::to_string(omega) + "}]", keys,
                  dev);
}

/// Under sway_force_run(u_d, omega): the tail's RMS(y_e) with `keys` below `factor` times that
/// with `other` and below `bound`, and TV(tau_r) no more than 10 % above.
void expect_smaller_error(double u_d, double omega, const std::string& keys,
                          const std::string& other, double factor, double bound) {
  const RunArtifacts a = sway_force_run(u_d, omega, keys), b = sway_force_run(u_d, omega, other);
  ASSERT_EQ(a.result.status, RunStatus::ok);
  ASSERT_EQ(b.result.status, RunStatus::ok);
  EXPECT_LT(a.result.metrics.rms_ye_tail, factor * b.result.metrics.rms_ye_tail) << omega;
  EXPECT_LT(a.result.metrics.rms_ye_tail, bound) << omega;
  EXPECT_LT(a.result.metrics.tv_tau_r, 1.1 * b.result.metrics.tv_tau_r) << omega;
}

}  // namespace

TEST(WrongWayCourse, SideForceFilterFollowsASwayForceTheSideslipFilterLags) {
  // At 0.3 m/s (z = 0.055 rad/s) a sway force at 0.01 and 0.05 rad/s: with the side force
  // through 1 / (tau s + 1)^2 alone the tail's RMS(y_e) falls by more than a tenth against the
  // side force inside T_beta's low pass, with inputs that vary no more. (The filter alone: its
  // shaping, tested below, off.) Against a T_beta of 0.3 Delta / u_d
  // (16 s here; measured: a quarter at 0.01 rad/s, 14 % at 0.05); at the default 0.2 Delta / u_d
  // (11 s) the lag it takes back is smaller: 0.0895 against 0.0935 m at 0.05 rad/s.
  const ControllerContext ctx = context_of(preset("cybership2"), 0.3);
  const std::string T_beta =
      "sideslip_filter_time: " + std::to_string(resolve_aftc_params(AftcParams{}, ctx).law.Delta) +
      ", ";  // 0.3 Delta / u_d at u_d = 0.3 m/s
  for (const double omega : {0.01, 0.05})
    expect_smaller_error(0.3, omega, T_beta + "side_force_frequency_time: 0",
                         T_beta + "side_force_filter_time: 0", 0.9, 0.1);
}

TEST(WrongWayCourse, AFasterSideForceFilterCyclesThroughTheModelsDeviation) {
  // Why the rule stops at 2.5 / omega_h: with tau = 1.5 s the side force, which holds the
  // plant's deviation from the nominal model in the heading loop's own motion, closes a limit
  // cycle at about omega_h (TV(tau_r) over ten times the rule's); without the deviation the same
  // filter does not cycle.
  // (the filter alone: its shaping off)
  const std::string off = "side_force_frequency_time: 0";
  const RunArtifacts rule = sway_force_run(0.3, 0.05, off);
  const RunArtifacts fast = sway_force_run(0.3, 0.05, off + ", side_force_filter_time: 1.5");
  const RunArtifacts exact = sway_force_run(0.3, 0.05, off + ", side_force_filter_time: 1.5", 0.0);
  for (const RunArtifacts* r : {&rule, &fast, &exact}) ASSERT_EQ(r->result.status, RunStatus::ok);
  EXPECT_GT(fast.result.metrics.tv_tau_r, 10.0 * rule.result.metrics.tv_tau_r);
  EXPECT_LT(exact.result.metrics.tv_tau_r, 2.0 * rule.result.metrics.tv_tau_r);
}

TEST(WrongWayCourse, SideForceShapingAnswersASwayForceAboveTheZero) {
  // At 0.15 m/s (z = 0.022 rad/s) a sway force at 0.05 rad/s, above the zero, where the heading
  // that cancels it is 0.40 of the static compensation with a lead of 66 degrees: unshaped the
  // compensation (gain 1, the filter's lag) leaves 0.128 m of RMS(y_e) in the tail, shaped
  // 0.023 m (measured); at 0.01 rad/s, below the zero, 0.235 against 0.317 m (0.196 without the
  // level, which passes 35 % of a tone this slow: "SideForceShapingKeepsASteadyForceUnderATone"
  // is what it is for). The inputs vary no more. The estimate of the side force's frequency ends
  // within 10 % of the force's own.
  expect_smaller_error(0.15, 0.01, "", "side_force_frequency_time: 0", 0.85, 0.3);
  expect_smaller_error(0.15, 0.05, "", "side_force_frequency_time: 0", 0.25, 0.05);
  const Scenario s = load_scenario_text(
      "duration: 1500\npath: {type: straight}\n"
      "vessel: {preset: cybership2, deviation: {k_u: 0.1, k_v: 0.1, k_r: 0.1}}\n"
      "environment: {disturbance: {v: {terms: [{amplitude: 0.01, omega: 0.05}]}}}\n"
      "initial_state: {x: 0, y: 0, psi_deg: 0, u: 0.15}\ncontroller: {type: aftc, u_d: 0.15}\n",
      "cs2-sway-force");
  AftcController c(controller_context(s), s.controller.aftc);
  ASSERT_EQ(simulate(s.loop, s.truth, s.initial, c, nullptr).status, RunStatus::ok);
  const FrequencyEstimatorState& f = c.last_step().state.units.side_force.frequency;
  ASSERT_GT(f.power[1], 0.0);
  EXPECT_NEAR(std::sqrt(f.curvature[1] / f.power[1]), 0.05, 0.005);
}

TEST(WrongWayCourse, SideForceShapingKeepsASteadyForceUnderATone) {
  // A steady sway force with a tone on it (0.01 N and 0.01 N at 0.05 rad/s, 0.15 m/s): the level
  // takes the steady part out of the estimate and compensates it whole; shaped as one signal
  // (the first version) the tail's RMS(y_e) was 0.175 m, with the filter alone 0.120 m, with the
  // level 0.037 m (measured).
  const std::string sway = "constant: 0.01, terms: [{amplitude: 0.01, omega: 0.05}]";
  const auto run = [&](const std::string& keys) { return sway_run(0.15, sway, keys, 0.1); };
  const RunArtifacts shaped = run(""), plain = run("side_force_frequency_time: 0");
  ASSERT_EQ(shaped.result.status, RunStatus::ok);
  ASSERT_EQ(plain.result.status, RunStatus::ok);
  EXPECT_LT(shaped.result.metrics.rms_ye_tail, 0.5 * plain.result.metrics.rms_ye_tail);
  EXPECT_LT(shaped.result.metrics.rms_ye_tail, 0.05);
}

TEST(WrongWayCourse, ShapingTurnZeroFollowsTheSwayDampingOfTheCompensatedTurn) {
  // shaping_turn_zero (on in the robust profile): the shaping's zero z taken where the sway damping
  // of the compensated turn puts it, z (d22 + 2 d22_v |v| + 3 d22_vv v^2) / d22 with v = u beta_m
  // (the low-passed compensation). On the 50 m circle at 0.15 m/s (sway about 0.02 m/s, the zero
  // from 0.022 to about 0.05 rad/s) under a sway force of 0.01 N at 0.05 rad/s the tone asks for
  // more of the static compensation and less lead than the zero at rest says: measured, tail
  // RMS(y_e) 0.0184 against 0.0332 m, TV(tau_r) 2.83 against 2.81 N m.
  const auto circle_run = [](const std::string& keys) {  // on the circle, from its start
    return sway_run(0.15, "terms: [{amplitude: 0.01, omega: 0.05}]", keys, 0.1,
                    "{type: circle, radius: 50}", "x: 50, y: 0, psi_deg: 90");
  };
  const RunArtifacts on = circle_run(""), off = circle_run("shaping_turn_zero: off");
  ASSERT_EQ(on.result.status, RunStatus::ok);
  ASSERT_EQ(off.result.status, RunStatus::ok);
  EXPECT_LT(on.result.metrics.rms_ye_tail, 0.7 * off.result.metrics.rms_ye_tail);
  EXPECT_LT(on.result.metrics.rms_ye_tail, 0.025);
  EXPECT_LT(on.result.metrics.tv_tau_r, 1.1 * off.result.metrics.tv_tau_r);
  // Resolved on in the robust profile, off in the paper's.
  const ControllerContext ctx = context_of(preset("cybership2"), 0.15);
  EXPECT_TRUE(resolve_aftc_params(AftcParams{}, ctx).side_force.turn_zero);
  EXPECT_FALSE(resolve_aftc_params(AftcParams::paper(), ctx).side_force.turn_zero);
}

TEST(WrongWayCourse, SideForceTakenIsTheLevelAndTheShapedRest) {
  // With the shaping on, the side force the compensation takes in an update is, of the states at
  // its start, m + T_beta m' + shaped_side_force(y1 - m, y1' - m', w), m the estimator's level
  // (1 / (T_m s + 1)^2, T_m = 3 T_w), w its estimate, with the controller's own constants (the
  // zero at rest: shaping_turn_zero off).
  const Scenario s = load_scenario_text(
      "duration: 300\npath: {type: straight}\nvessel: {preset: cybership2}\n"
      "environment: {disturbance: {v: {constant: 0.005, terms: [{amplitude: 0.01, omega: "
      "0.05}]}}}\ninitial_state: {x: 0, y: 0, psi_deg: 0, u: 0.3}\n"
      "controller: {type: aftc, u_d: 0.3, aftc: {shaping_turn_zero: off}}\n",
      "cs2-shaped-side-force");
  const ControllerContext ctx = controller_context(s);
  AftcController c(ctx, s.controller.aftc);
  const AftcConfig& p = c.config();
  ASSERT_GT(p.side_force.frequency_time, 0.0);
  ASSERT_EQ(simulate(s.loop, s.truth, s.initial, c, nullptr).status, RunStatus::ok);
  const AftcStep& st = c.last_step();
  const SecondOrderLowPassState& f = st.state.units.side_force.filter;
  const FrequencyEstimatorState& e = st.state.units.side_force.frequency;
  const double tau = p.side_force.filter_time, T = p.course_to_heading.filter_time;
  const double T_m = 3.0 * p.side_force.frequency_time;
  const double y1 = f.y1, y1_rate = (f.y2 - f.y1) / tau;
  const double m = e.level.y1, m_rate = (e.level.y2 - e.level.y1) / T_m;
  const double w2 = std::max(0.0, e.curvature[1]) / e.power[1];
  EXPECT_GT(w2, 0.0);
  const SideForceShaping shaping =
      side_force_shaping(course_response(ctx.nominal, ctx.nominal_terms, 0.3).zero, tau, T);
  EXPECT_NEAR(st.units.side_force,
              m + T * m_rate + shaped_side_force(y1 - m, y1_rate - m_rate, w2, shaping), 1e-15);
  EXPECT_GT(std::abs(m), 1e-4);  // the level holds the steady part
}

TEST(WrongWayCourse, SideForceAtTheTurnsZeroHasTheZeroScaledByTheSwayDamping) {
  // shaping_turn_zero (the robust default): the same, with the shaping's 1 / z scaled by
  // d22 / (d22 + (2 d22_v + 3 d22_vv v) v), v = |u beta_m| of the update's measurement and the
  // low-passed compensation's sideslip at its start; on the 50 m circle the factor is well
  // below 1.
  const Scenario s = load_scenario_text(
      "duration: 300\npath: {type: circle, radius: 50}\nvessel: {preset: cybership2}\n"
      "environment: {disturbance: {v: {constant: 0.005, terms: [{amplitude: 0.01, omega: "
      "0.05}]}}}\ninitial_state: {x: 50, y: 0, psi_deg: 90, u: 0.15}\n"
      "controller: {type: aftc, u_d: 0.15}\n",
      "cs2-turn-zero-side-force");
  const ControllerContext ctx = controller_context(s);
  AftcController c(ctx, s.controller.aftc);
  const AftcConfig& p = c.config();
  ASSERT_TRUE(p.side_force.turn_zero);
  const RunResult run = simulate(s.loop, s.truth, s.initial, c, nullptr);
  ASSERT_EQ(run.status, RunStatus::ok);
  const VesselState& x = run.final_state;
  const Measurement meas{run.t_end + s.loop.control_period, x.x, x.y, x.psi, x.u, x.v, x.r};
  c.update(meas);
  ASSERT_FALSE(c.fault());
  const AftcStep& st = c.last_step();
  const SecondOrderLowPassState& f = st.state.units.side_force.filter;
  const FrequencyEstimatorState& e = st.state.units.side_force.frequency;
  const double tau = p.side_force.filter_time, T = p.course_to_heading.filter_time;
  const double T_m = 3.0 * p.side_force.frequency_time;
  const double y1 = f.y1, y1_rate = (f.y2 - f.y1) / tau;
  const double m = e.level.y1, m_rate = (e.level.y2 - e.level.y1) / T_m;
  const double w2 = std::max(0.0, e.curvature[1]) / e.power[1];
  SideForceShaping shaping =
      side_force_shaping(course_response(ctx.nominal, ctx.nominal_terms, 0.15).zero, tau, T);
  const double v = std::abs(meas.u * st.state.units.course_to_heading.filtered);
  const ManeuveringTerms& t = ctx.nominal_terms;
  const double d22 = ctx.nominal.d22;
  const double factor = d22 / (d22 + (2.0 * t.d22_v + 3.0 * t.d22_vv * v) * v);
  EXPECT_LT(factor, 0.9);
  shaping.inv_zero *= factor;
  EXPECT_NEAR(st.units.side_force,
              m + T * m_rate + shaped_side_force(y1 - m, y1_rate - m_rate, w2, shaping),
              1e-13 * (1.0 + std::abs(st.units.side_force)));
}

TEST(WrongWayCourse, SideForceTakenIsTheFiltersValuePlusTheSideslipFiltersLead) {
  // Under a sway force that changes, the side force the compensation takes in an update is
  // y1 + T_beta (y2 - y1) / tau of the filter's states at the update's start, with T_beta the
  // sideslip filter's own time constant, and it differs from the estimate itself (without the
  // shaping, which "SideForceShaping..." below takes up).
  const Scenario s = load_scenario_text(
      "duration: 300\npath: {type: straight}\nvessel: {preset: cybership2}\n"
      "environment: {disturbance: {v: {terms: [{amplitude: 0.01, omega: 0.05}]}}}\n"
      "initial_state: {x: 0, y: 0, psi_deg: 0, u: 0.3}\n"
      "controller: {type: aftc, u_d: 0.3, aftc: {side_force_frequency_time: 0}}\n",
      "cs2-side-force-lead");
  AftcController c(controller_context(s), s.controller.aftc);
  ASSERT_GT(c.config().side_force.filter_time, 0.0);
  const RunResult r = simulate(s.loop, s.truth, s.initial, c, nullptr);
  ASSERT_EQ(r.status, RunStatus::ok);
  const AftcStep& st = c.last_step();
  const SecondOrderLowPassState& f = st.state.units.side_force.filter;
  ASSERT_TRUE(f.started);
  const double tau = c.config().side_force.filter_time,
               T = c.config().course_to_heading.filter_time;
  EXPECT_NEAR(st.units.side_force, f.y1 + T * (f.y2 - f.y1) / tau, 1e-15);
  EXPECT_GT(std::abs(st.units.side_force - st.units.side_force_estimate),
            1e-4);  // the lead is at work
}
