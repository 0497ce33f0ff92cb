// The 6-DOF Otter (include/coxswain/vessel/otter.hpp) and its twin-propeller allocation
// (thrusters.hpp) against analytic facts and against Fossen's Python Vehicle Simulator.
//
// PVS reference values: PVS vehicles/otter.py at commit c717e073 (2025-05-13), its own
// dynamics() and attitudeEuler() stepped at h = 0.001 s from rest for 60 s (straight) and 120 s
// (turn) by tools/pvs-otter-reference.py (docs/vessels.md). The values are equilibria, which a
// consistent integrator reaches whatever its order, so ours must agree to the equilibrium's
// rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "coxswain/scenario/scenario.hpp"
#include "coxswain/sim/closed_loop.hpp"
#include "coxswain/vessel/otter.hpp"
#include "coxswain/vessel/otter_steady_state.hpp"
#include "coxswain/vessel/thrusters.hpp"

using namespace coxswain;

namespace {

constexpr double kG = 9.81;

/// Runs the Otter from rest under constant shaft-speed commands.
OtterState run(const OtterModel& m, double n1, double n2, double T, double h,
               OtterState s = OtterState{}) {
  const double n[2] = {n1, n2};
  const long steps = std::lround(T / h);
  for (long k = 0; k < steps; ++k) s = otter_rk4_step(m, s, n, {}, h);
  return s;
}

}  // namespace

TEST(Otter, MassAndPropellerDataAreThePublishedOnes) {
  // PVS otter.py: m = 55 + 25 kg, M = diag(85.5, 162.5, 135, 24.89, 45.48, 42.65) on its diagonal,
  // M(2,6) = m_total x_g = 12.25 kg m, n_max = sqrt(0.5 * 24.4 g / k_pos) = 103.93 rad/s.
  const OtterModel m = make_otter_model({});
  EXPECT_NEAR(m.M[0][0], 85.5, 1e-12);
  EXPECT_NEAR(m.M[1][1], 162.5, 1e-12);
  EXPECT_NEAR(m.M[2][2], 135.0, 1e-12);
  EXPECT_NEAR(m.M[3][3], 24.89048478, 1e-8);
  EXPECT_NEAR(m.M[4][4], 45.48162109, 1e-8);
  EXPECT_NEAR(m.M[5][5], 42.6514502, 1e-7);
  EXPECT_NEAR(m.M[1][5], 12.25, 1e-12);
  EXPECT_NEAR(m.M[0][4], -19.75, 1e-12);
  EXPECT_NEAR(m.D[0], 24.4 * kG / (6 * 0.5144), 1e-12);
  EXPECT_NEAR(m.D[2], 605.40388378, 1e-7);
  EXPECT_NEAR(m.n_max, 103.93086427398005, 1e-10);
  EXPECT_NEAR(m.n_min, -101.73666550381692, 1e-10);
  EXPECT_NEAR(m.draft, 80.0 / 1025.0 / (2 * 0.4 * 0.25 * 2.0), 1e-15);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(m.M[i][j], m.M[j][i], 1e-12);  // symmetric
}

TEST(Otter, FullThrustWithoutPayloadIsTheSixKnotsTheDampingWasSizedFor) {
  // No payload: no trim, so the surge balance is 2 k_pos n_max^2 = 24.4 g = D11 u: u = 6 knots.
  OtterParams p;
  p.payload_mass = 0.0;
  const OtterModel m = make_otter_model(p);
  const OtterState s = run(m, m.n_max, m.n_max, 60.0, 0.01);
  EXPECT_NEAR(s.nu[0], 6.0 * 0.5144, 1e-9);
  EXPECT_EQ(s.nu[1], 0.0);  // symmetric: no sway, yaw or roll at all
  EXPECT_EQ(s.nu[5], 0.0);
  EXPECT_EQ(s.eta[3], 0.0);
  EXPECT_NEAR(s.eta[2], 0.0, 1e-9);
  EXPECT_NEAR(s.eta[4], 0.0, 1e-9);
}

TEST(Otter, FullThrustWithThePayloadMatchesPvs) {
  // PVS: u = 3.219740139501597 m/s, z = 0.0518353217286415 m, theta = -0.042178126796559204 rad.
  // The surge speed exceeds 6 knots because PVS adds the payload's weight in BODY, whose x
  // component mp g sin(-theta) pushes the trimmed craft forward (docs/vessels.md); checked
  // against that balance too.
  const OtterModel m = make_otter_model({});
  const OtterState s = run(m, m.n_max, m.n_max, 60.0, 0.01);
  EXPECT_NEAR(s.nu[0], 3.219740139501597, 1e-9);
  EXPECT_NEAR(s.eta[2], 0.0518353217286415, 1e-9);
  EXPECT_NEAR(s.eta[4], -0.042178126796559204, 1e-9);
  const double balance = (24.4 * kG - 25.0 * kG * std::sin(s.eta[4])) / m.D[0];
  EXPECT_NEAR(s.nu[0], balance, 1e-9);
}

TEST(Otter, SteadyTurnMatchesPvs) {
  // Left propeller at n_max, right at n_max / 2: PVS settles at u = 1.906612848240583,
  // v = -0.21587273214567604, r = 0.29598978890989164, phi = -0.012888120903793356, a turning
  // circle of 12.9647 m (2 U / r).
  const OtterModel m = make_otter_model({});
  const OtterState s = run(m, m.n_max, 0.5 * m.n_max, 120.0, 0.01);
  EXPECT_NEAR(s.nu[0], 1.906612848240583, 1e-8);
  EXPECT_NEAR(s.nu[1], -0.21587273214567604, 1e-8);
  EXPECT_NEAR(s.nu[5], 0.29598978890989164, 1e-8);
  EXPECT_NEAR(s.eta[3], -0.012888120903793356, 1e-8);
  EXPECT_NEAR(2.0 * std::hypot(s.nu[0], s.nu[1]) / s.nu[5], 12.9647, 1e-3);
}

TEST(Otter, MirrorSymmetric) {
  // Swapping the propellers mirrors the motion about the x axis: y, psi, v, r, phi, p change
  // sign, the rest stays.
  const OtterModel m = make_otter_model({});
  const OtterState a = run(m, 90.0, 40.0, 30.0, 0.01);
  const OtterState b = run(m, 40.0, 90.0, 30.0, 0.01);
  const double tol = 1e-9;
  for (int i : {0, 2, 4}) EXPECT_NEAR(b.eta[i], a.eta[i], tol) << i;
  for (int i : {1, 3, 5}) EXPECT_NEAR(b.eta[i], -a.eta[i], tol) << i;
  for (int i : {0, 2, 4}) EXPECT_NEAR(b.nu[i], a.nu[i], tol) << i;
  for (int i : {1, 3, 5}) EXPECT_NEAR(b.nu[i], -a.nu[i], tol) << i;
  EXPECT_GT(std::abs(a.eta[5]), 1.0);  // it did turn
}

TEST(Otter, KineticEnergyConservedWithoutDampingRestoringAndInput) {
  // C_RB and C_A do no work: with D, the quadratic yaw and cross-flow drag, the restoring forces
  // and the payload weight removed and the propellers still, E = 1/2 nu^T M nu stays constant up
  // to RK4's error (below 1e-9 relative over 20 s at h = 0.005 s).
  OtterModel m = make_otter_model({});
  for (double& d : m.D) d = 0.0;
  m.yaw_quadratic = 0.0;
  m.crossflow = 0.0;
  m.G33 = m.G44 = m.G55 = 0.0;
  m.params.payload_mass = 0.0;
  OtterState s;
  const double nu0[6] = {1.5, -0.3, 0.1, 0.2, -0.1, 0.4};
  for (int i = 0; i < 6; ++i) s.nu[i] = nu0[i];
  const double e0 = otter_kinetic_energy(m, s);
  double worst = 0.0;
  for (int k = 0; k < 4000; ++k) {
    s = run(m, 0.0, 0.0, 0.005, 0.005, s);
    worst = std::max(worst, std::abs(otter_kinetic_energy(m, s) - e0));
  }
  EXPECT_LT(worst / e0, 1e-9);
}

TEST(Otter, KineticEnergyNeverGrowsCoasting) {
  // Propellers stopped, no payload (no external force): hydrostatics aside (the craft starts
  // upright at its equilibrium), damping only dissipates. E must fall monotonically to rounding.
  OtterParams p;
  p.payload_mass = 0.0;
  const OtterModel m = make_otter_model(p);
  OtterState s;
  s.nu[0] = 2.0;
  s.nu[1] = 0.5;
  s.nu[5] = 0.3;
  double e = otter_kinetic_energy(m, s);
  const double e0 = e;
  for (int k = 0; k < 3000; ++k) {
    s = run(m, 0.0, 0.0, 0.01, 0.01, s);
    const double en = otter_kinetic_energy(m, s) +
                      0.5 * (m.G33 * s.eta[2] * s.eta[2] + m.G44 * s.eta[3] * s.eta[3] +
                             m.G55 * s.eta[4] * s.eta[4]);
    EXPECT_LE(en, e * (1.0 + 1e-9)) << k;
    e = en;
  }
  EXPECT_LT(e, 0.05 * e0);
}

TEST(Otter, Rk4IsFourthOrder) {
  // Speeding up straight ahead (propeller lag, surge, and the heave and pitch the payload trim
  // excites): the error at 4 s against a fine reference falls by 2^4 = 16 per halving of h.
  // Turning runs are not used: there the cross-flow terms abs(v + x r)(v + x r) of stations where
  // v + x r changes sign have a kink in their second derivative, a property of the model that
  // lowers any integrator's order locally.
  const OtterModel m = make_otter_model({});
  OtterState s0;
  s0.nu[0] = 0.5;
  s0.n[0] = s0.n[1] = 50.0;
  auto at = [&](int n) { return run(m, 90.0, 90.0, 4.0, 4.0 / n, s0); };
  const OtterState ref = at(12800);
  auto err = [&](int n) {
    const OtterState s = at(n);
    double e = 0.0;
    for (int i = 0; i < 6; ++i)
      e += std::abs(s.eta[i] - ref.eta[i]) + std::abs(s.nu[i] - ref.nu[i]);
    return e;
  };
  const double e1 = err(200), e2 = err(400), e3 = err(800);  // h = 0.02 ... 0.005 s
  EXPECT_NEAR(e1 / e2, 16.0, 1.6);
  EXPECT_NEAR(e2 / e3, 16.0, 1.6);
}

TEST(TwinThrusters, AllocationRoundTripsInsideTheAchievableSet) {
  const OtterModel m = make_otter_model({});
  const TwinThrusters t = otter_thrusters(m);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> T(t.thrust_min(), t.thrust_max());
  for (int i = 0; i < 2000; ++i) {
    const double thrust[2] = {T(rng), T(rng)};
    const Wrench cmd = twin_wrench(t, thrust);  // achievable by construction
    double n[2];
    allocate_twin(t, cmd, n);
    double back[2];
    otter_thrust(m, n, back);
    const Wrench w = twin_wrench(t, back);
    EXPECT_NEAR(w.tau_u, cmd.tau_u, 1e-10);
    EXPECT_NEAR(w.tau_r, cmd.tau_r, 1e-10);
    const Wrench a = twin_achievable(t, cmd);
    EXPECT_NEAR(a.tau_u, cmd.tau_u, 1e-12);
    EXPECT_NEAR(a.tau_r, cmd.tau_r, 1e-12);
  }
}

TEST(TwinThrusters, SaturationKeepsTheYawMomentFirst) {
  // Full surge plus a yaw moment: both cannot be had; the moment is kept exactly and the surge
  // force is reduced until the faster propeller is at its limit.
  const TwinThrusters t = otter_thrusters(make_otter_model({}));
  const double tmax = t.thrust_max(), tmin = t.thrust_min();
  const Wrench cmd{2.0 * tmax, 20.0};
  double thrust[2];
  twin_thrusts(t, cmd, thrust);
  const Wrench a = twin_wrench(t, thrust);
  EXPECT_NEAR(a.tau_r, 20.0, 1e-12);
  EXPECT_NEAR(thrust[0], tmax, 1e-12);                       // left at its limit
  EXPECT_NEAR(a.tau_u, 2.0 * tmax - 20.0 / t.lever, 1e-10);  // surge gave way
  // A moment beyond what the pair can make is clamped to l (T_max - T_min), surge to the
  // only common part left: T1 = T_max, T2 = T_min.
  const Wrench big = twin_achievable(t, {0.0, 1e4});
  EXPECT_NEAR(big.tau_r, t.lever * (tmax - tmin), 1e-10);
  EXPECT_NEAR(big.tau_u, tmax + tmin, 1e-10);
  // Every command lands inside the propellers' bounds.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> F(-1000.0, 1000.0);
  for (int i = 0; i < 2000; ++i) {
    twin_thrusts(t, {F(rng), F(rng)}, thrust);
    for (double x : thrust) {
      EXPECT_LE(x, tmax * (1 + 1e-15));
      EXPECT_GE(x, tmin * (1 + 1e-15));
    }
  }
  const ActuatorLimits box = t.bounding_box();
  EXPECT_NEAR(box.tau_u_max, 24.4 * kG, 1e-9);  // both propellers at full bollard pull
  EXPECT_NEAR(box.tau_u_min, -13.6 * kG, 1e-9);
}

TEST(OtterClosedLoop, LosPidFollowsALineSeeingOnlyTheHorizontalPlane) {
  // The controller is given the horizontal diagonal model (M11, M22, M66, D11, D22, D66) and
  // the achievable set; the Otter's heave, roll and pitch are unmodelled. From 10 m off the line
  // it converges to within 0.2 m in 60 s at 1.5 m/s.
  Scenario s =
      default_scenario({"vessel.preset=otter", "controller.type=los-pid", "controller.u_d=1.5",
                        "initial_state.y=10", "initial_state.u=1.5", "duration=60"});
  ASSERT_TRUE(s.truth.otter.has_value());
  auto c = make_controller(s);
  EXPECT_TRUE(c->context().thrusters.has_value());
  EXPECT_NEAR(c->context().nominal.m33, s.truth.otter->M[5][5], 1e-12);
  Recorder rec(record_columns(*c, nullptr, &s.loop, &s.truth), record_capacity(s.loop));
  const RunResult r = simulate(s.loop, s.truth, s.initial, *c, &rec);
  ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
  EXPECT_LT(std::abs(r.final_state.y), 0.2);
  EXPECT_NEAR(r.final_state.u, 1.5, 0.05);
  // the propeller columns: commands within the limits, speeds following them
  const std::size_t n1 = rec.column_index("n1"), n1c = rec.column_index("n1_cmd");
  ASSERT_NE(n1, Recorder::npos);
  const auto data = rec.data();
  for (std::size_t k = 0; k < rec.rows(); ++k) {
    EXPECT_LE(data[k * rec.columns() + n1c], s.truth.otter->n_max);
    EXPECT_GE(data[k * rec.columns() + n1c], s.truth.otter->n_min);
  }
}

TEST(OtterClosedLoop, StartIsAnEquilibriumAfloatInItsTrim) {
  // Ahead, at rest (+0 and -0 alike) and astern the start state is at rest in every degree of
  // freedom but the run, with the shafts holding it: nu' = 0 and z' = 0 under its own shaft
  // speeds. The payload sinks the hull 3.6-5.0 cm and trims it bow down (theta < 0).
  const OtterModel m = make_otter_model(OtterParams{});
  for (const double u : {0.0, -0.0, 0.75, 1.5, 3.0, -0.5}) {
    const OtterState s = otter_start_state(m, VesselState{1.0, 2.0, 7.0, u, 0.0, 0.0});
    EXPECT_EQ(s.nu[0], u);
    EXPECT_NEAR(s.eta[5], 7.0 - 2.0 * kPi, 1e-15);
    EXPECT_GT(s.eta[2], 0.035) << u;
    EXPECT_LT(s.eta[4], -0.02) << u;
    EXPECT_EQ(s.n[0], s.n[1]);
    OtterState ds;
    otter_derivative(m, s, attitude_trig(s), s.n, 0.0, 0.0, {}, ds);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(ds.nu[i], 0.0, 1e-9) << "u " << u << " axis " << i;
    EXPECT_NEAR(ds.eta[2], 0.0, 1e-9) << u;
    EXPECT_NEAR(ds.n[0], 0.0, 1e-9) << u;
  }
  // Upright at the waterline, the shafts at D11 u: asked for (`start: waterline`, PVS's start),
  // beyond the top speed (about 3.2 m/s: no thrust holds the run), and without a payload (its
  // trim is the waterline itself).
  OtterParams pvs;
  pvs.start = "waterline";
  OtterParams empty;
  empty.payload_mass = 0.0;
  for (const auto& [model, u] : {std::pair{make_otter_model(pvs), 1.5}, std::pair{m, 3.3},
                                 std::pair{make_otter_model(empty), 1.5}}) {
    const OtterState s = otter_start_state(model, VesselState{0.0, 0.0, 0.0, u, 0.0, 0.0});
    EXPECT_NEAR(s.eta[2], 0.0, 1e-12) << u;
    EXPECT_NEAR(s.eta[4], 0.0, 1e-12) << u;
    const double thrust =
        std::min(model.k_pos * s.n[0] * s.n[0], model.k_pos * model.n_max * model.n_max);
    EXPECT_NEAR(2.0 * thrust,
                std::min(model.D[0] * u, 2.0 * model.k_pos * model.n_max * model.n_max), 1e-6)
        << u;
  }  // A trim too steep to start in: 45 kg at 1 m forward trims the hull past 0.2 rad bow down,
  // an equilibrium Newton finds, which the start does not take.
  OtterParams bow_heavy;
  bow_heavy.payload_mass = 45.0;
  bow_heavy.payload_x = 1.0;
  const OtterModel heavy = make_otter_model(bow_heavy);
  const OtterSteadyState steep = otter_steady_state(heavy, 0.0, 0.0);
  ASSERT_TRUE(steep.exists);
  EXPECT_LT(steep.state.eta[4], -0.2);
  EXPECT_GT(steep.tau_u, 2.0 * otter_thrusters(heavy).thrust_min());  // the angle rejects it
  EXPECT_EQ(otter_start_state(heavy, VesselState{}).eta[4], 0.0);
}

TEST(OtterClosedLoop, CruisingStartOnTheLineDoesNotBob) {
  // Started on the line at the speed it is asked to keep, the hull neither drops nor pitches:
  // heave and trim stay within 1 mm and 1 mrad of the start over 30 s (upright at the
  // waterline it fell 4 cm and pitched 39 mrad in the first 0.7 s).
  Scenario s = default_scenario({"vessel.preset=otter", "controller.type=los-pid",
                                 "controller.u_d=1.5", "initial_state.u=1.5", "duration=30"});
  auto c = make_controller(s);
  Recorder rec(record_columns(*c, nullptr, &s.loop, &s.truth), record_capacity(s.loop));
  const RunResult r = simulate(s.loop, s.truth, s.initial, *c, &rec);
  ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
  const std::size_t z = rec.column_index("z"), th = rec.column_index("theta_pitch");
  ASSERT_NE(z, Recorder::npos);
  const auto data = rec.data();
  const double z0 = data[z], th0 = data[th];
  EXPECT_GT(z0, 0.04);
  double dz = 0.0, dth = 0.0;
  for (std::size_t k = 0; k < rec.rows(); ++k) {
    dz = std::max(dz, std::abs(data[k * rec.columns() + z] - z0));
    dth = std::max(dth, std::abs(data[k * rec.columns() + th] - th0));
  }
  EXPECT_LT(dz, 1e-3);
  EXPECT_LT(dth, 1e-3);
}

TEST(OtterClosedLoop, RecordColumnsAreUniqueWithEverySectionOn) {
  // A route, sensors and a decimated record with their envelope: each column named once (the
  // pitch is theta_pitch, theta the path variable), the envelope last.
  Scenario s = default_scenario(
      {"vessel.preset=otter", "controller.type=los-pid", "sensors.preset=gnss-compass",
       "path={type: waypoints, points: [[0, 0], [50, 0], [50, 50]]}", "output.record_every=10"});
  auto c = make_controller(s);
  const auto cols = record_columns(*c, nullptr, &s.loop, &s.truth);
  const std::set<std::string> unique(cols.begin(), cols.end());
  EXPECT_EQ(unique.size(), cols.size());
  EXPECT_EQ(unique.count("theta_pitch"), 1u);
  EXPECT_EQ(unique.count("leg"), 1u);
  EXPECT_EQ(unique.count("x_meas"), 1u);
  EXPECT_EQ(cols.back(), c->signal_names().back() + "_max");
}

TEST(OtterClosedLoop, SaturationIsTheCommandOutsideTheAchievableSetNotThePropellerLag) {
  // Cruising on the line at 1.5 m/s (about half of full thrust) the command lies inside the
  // achievable set, while the lagging propeller thrust differs from it in every period: the
  // saturated fractions count only commands the set clips. A command far beyond full thrust
  // (u_d = 5 m/s: the Otter's top speed is about 3 m/s, 6 knots) is clipped in most periods.
  const auto run = [](const std::string& u_d) {
    Scenario s = default_scenario({"vessel.preset=otter", "controller.type=los-pid",
                                   "controller.u_d=" + u_d, "initial_state.u=1.5", "duration=60"});
    auto c = make_controller(s);
    return simulate(s.loop, s.truth, s.initial, *c, nullptr);
  };
  const RunResult cruise = run("1.5");
  ASSERT_EQ(cruise.status, RunStatus::ok) << cruise.reason;
  EXPECT_EQ(cruise.metrics.saturated_fraction_tail_tau_u, 0.0);
  EXPECT_EQ(cruise.metrics.saturated_fraction_tail_tau_r, 0.0);
  EXPECT_LT(cruise.metrics.saturated_fraction_tau_u, 0.05);
  const RunResult flat_out = run("5");
  ASSERT_EQ(flat_out.status, RunStatus::ok) << flat_out.reason;
  EXPECT_GT(flat_out.metrics.saturated_fraction_tail_tau_u, 0.9);
}

TEST(OtterPropellers, RateLimitedStepFollowsTheAnalyticRamp) {
  // A step of the command from 0 to n_max (and to n_min) with |n'| <= L: the shaft ramps at L
  // while the lag asks for more, (n_c - n) / T_n > L, i.e. up to n_max - L T_n at
  // t1 = n_max / L - T_n, then follows the lag: n = n_max - L T_n exp(-(t - t1) / T_n). With a
  // short lag (T_n -> 0) that is the pure rate limit: linear, reaching n_max at n_max / L.
  for (const double T_n : {0.1, 1e-3}) {
    for (const bool up : {true, false}) {
      SCOPED_TRACE(testing::Message() << "T_n " << T_n << (up ? " up" : " down"));
      OtterParams p;
      p.propeller_time_constant = T_n;
      p.propeller_rate_limit = 150.0;  // rad/s^2
      const OtterModel m = make_otter_model(p);
      const double L = p.propeller_rate_limit, target = up ? m.n_max : m.n_min;
      const double sign = up ? 1.0 : -1.0, t1 = std::abs(target) / L - T_n;
      const double h = T_n * 0.01;
      OtterState s;
      double worst = 0.0;
      const long steps = std::lround((t1 + 5.0 * T_n) / h);
      for (long k = 1; k <= steps; ++k) {
        s = run(m, target, target, h, h, s);
        const double t = k * h;
        const double analytic =
            t <= t1 ? sign * L * t : target - sign * L * T_n * std::exp(-(t - t1) / T_n);
        worst = std::max(worst, std::abs(s.n[0] - analytic));
        ASSERT_EQ(s.n[0], s.n[1]);
      }
      // RK4 is exact on the ramp and loses its order for the one step across the clamp's kink:
      // measured 2e-5 rad/s (T_n = 0.1 s) and 4e-7 rad/s (T_n = 1e-3 s) at h = T_n / 100.
      EXPECT_LT(worst, 1e-6 * std::abs(target));
      if (T_n < 0.01) {  // the pure ramp: n_max reached at n_max / L to L T_n (0.15 rad/s)
        OtterState r;
        r = run(m, target, target, std::abs(target) / L, h, r);
        EXPECT_NEAR(r.n[0], target, L * T_n);
      }
    }
  }
  // Without the key, no bound: the lag alone (n' = n_max / T_n = 1039 rad/s^2 at the step).
  const OtterModel free = make_otter_model({});
  EXPECT_TRUE(std::isinf(free.params.propeller_rate_limit));
  OtterState s;
  OtterState ds;
  const double n[2] = {free.n_max, free.n_max};
  otter_derivative(free, s, attitude_trig(s), n, 0.0, 0.0, {}, ds);
  EXPECT_DOUBLE_EQ(ds.n[0], free.n_max / free.params.propeller_time_constant);
}
