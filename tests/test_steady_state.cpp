// Steady turns of the general 3-DOF model and of the 6-DOF Otter (steady_state.hpp,
// otter_steady_state.hpp), the feasibility check of the field battery and the path-fit warnings:
// against the plants' own derivatives, the diagonal closed form, the surge damping by hand and
// the Otter's steady turn as Fossen's PVS settles it (tests/test_otter.cpp's reference values).
#include <gtest/gtest.h>

#include <cmath>

#include "coxswain/experiment/path_fit.hpp"
#include "coxswain/scenario/scenario.hpp"
#include "coxswain/vessel/otter_steady_state.hpp"
#include "coxswain/vessel/steady_state.hpp"
#include "coxswain/vessel/vessel_presets.hpp"

using namespace coxswain;

namespace {

const VesselPreset& cybership2() {
  static const VesselPreset p = *find_vessel_preset("cybership2");
  return p;
}

}  // namespace

TEST(SteadyTurnGeneral, HoldsTheFullCyberShipIIInEquilibrium) {
  const VesselPreset& cs = cybership2();
  const ModelDeviation dev{0.1, 0.2, 0.3};
  for (const double kappa : {1.0 / 50.0, -1.0 / 20.0, 1.0 / 5.0}) {
    const SteadyTurn t = steady_turn(cs.params, cs.terms, 0.3, kappa, dev);
    ASSERT_TRUE(t.exists) << kappa;
    EXPECT_NEAR(t.r, kappa * std::hypot(t.u, t.v), 1e-15);
    // The plant itself, with the turn's inputs and no sway force: every acceleration zero.
    const VesselState s{0.0, 0.0, 0.0, t.u, t.v, t.r};
    const VesselState ds =
        maneuvering_derivative(cs.params, cs.terms, dev, s, {t.tau_u, t.tau_r}, {});
    EXPECT_NEAR(ds.u, 0.0, 1e-14) << kappa;
    EXPECT_NEAR(ds.v, 0.0, 1e-14) << kappa;
    EXPECT_NEAR(ds.r, 0.0, 1e-14) << kappa;
    EXPECT_LT(t.v * kappa, 0.0);  // the turn's sway points out of it (Coriolis and Y_r)
  }
}

TEST(SteadyTurnGeneral, StraightRunCostsTheNonlinearSurgeDamping) {
  // CyberShip II at 0.6 m/s: (d11 + d11_u u + d11_uu u^2) u = 0.72253 * 0.6 + 1.32742 * 0.36 +
  // 5.86643 * 0.216 = 2.1785 N (2.179 to four digits), beyond its 2 N limit; the diagonal model
  // says 0.43 N.
  const VesselPreset& cs = cybership2();
  const SteadyTurn t = steady_turn(cs.params, cs.terms, 0.6, 0.0);
  ASSERT_TRUE(t.exists);
  EXPECT_NEAR(t.tau_u, 0.72253 * 0.6 + 1.32742 * 0.36 + 5.86643 * 0.216, 1e-12);
  EXPECT_EQ(t.v, 0.0);
  EXPECT_EQ(t.tau_r, 0.0);
  const auto why = steady_shortfalls(demand_of(t, cs.params, 0.6, {}), cs.limits);
  ASSERT_EQ(why.size(), 1u);
  EXPECT_NE(why[0].find("steady surge force 2.179 N"), std::string::npos) << why[0];
}

TEST(SteadyTurnGeneral, DiagonalTermsGiveTheClosedFormBitForBit) {
  const VesselParams p = find_vessel_preset("paper-usv")->params;
  for (const double kappa : {0.0, 0.02, -0.1}) {
    const SteadyTurn a = steady_turn(p, ManeuveringTerms{}, 1.3, kappa, {0.1, 0.1, 0.1});
    const SteadyTurn b = steady_turn(p, 1.3, kappa, {0.1, 0.1, 0.1});
    EXPECT_EQ(a.v, b.v);
    EXPECT_EQ(a.tau_u, b.tau_u);
    EXPECT_EQ(a.tau_r, b.tau_r);
  }
}

TEST(SteadyTurnGeneral, NoRootMeansNoTurn) {
  // A turn of radius 0.1 m at 1 m/s: no sway balance below 80 degrees of sideslip.
  const VesselPreset& cs = cybership2();
  EXPECT_FALSE(steady_turn(cs.params, cs.terms, 1.0, 10.0).exists);
}

TEST(OtterSteadyTurn, MatchesTheTurnPvsSettlesIn) {
  // tests/test_otter.cpp: left propeller at n_max, right at n_max / 2, PVS settles at
  // u = 1.906612848240583, v = -0.21587273214567604, r = 0.29598978890989164,
  // phi = -0.012888120903793356 (2 U / r = 12.9647 m). Asked for that surge speed on that
  // circle (kappa = r / U), Newton must find the same turn and the two propellers' thrusts.
  const OtterModel m = make_otter_model({});
  const double u = 1.906612848240583, v = -0.21587273214567604, r = 0.29598978890989164;
  const SteadyTurn t = otter_steady_turn(m, u, r / std::hypot(u, v));
  ASSERT_TRUE(t.exists);
  EXPECT_NEAR(t.v, v, 2e-3);
  EXPECT_NEAR(t.r, r, 2e-3);
  EXPECT_NEAR(t.roll, -0.012888120903793356, 2e-4);
  const double T1 = m.k_pos * m.n_max * m.n_max, T2 = 0.25 * T1;
  EXPECT_NEAR(t.tau_u, T1 + T2, 0.01 * (T1 + T2));
  EXPECT_NEAR(t.tau_r, m.lever * (T1 - T2), 0.01 * m.lever * (T1 - T2));
}

TEST(OtterSteadyTurn, StraightRunAtFullThrustIsThePublishedSpeed) {
  // tests/test_otter.cpp: both propellers at n_max, PVS settles at u = 3.219740139501597 m/s.
  const OtterModel m = make_otter_model({});
  const SteadyTurn t = otter_steady_turn(m, 3.219740139501597, 0.0);
  ASSERT_TRUE(t.exists);
  EXPECT_NEAR(t.tau_u, 2.0 * m.k_pos * m.n_max * m.n_max, 1e-6);
  EXPECT_NEAR(t.v, 0.0, 1e-12);
  EXPECT_NEAR(t.tau_r, 0.0, 1e-9);
}

TEST(OtterSteadyTurn, ShortfallsAreThePropellersNotTheBox) {
  // The box around the achievable set has tau_u up to 2 T_max and |tau_r| up to l (T_max -
  // T_min) at once; the propellers cannot give both. A straight run at 90 % of full speed fits
  // the box's surge and needs no moment; the same with a 30 N m yaw disturbance pushes the
  // outer propeller past 80 % of T_max.
  const OtterModel m = make_otter_model({});
  const TwinThrusters tw = otter_thrusters(m);
  const SteadyTurn t = otter_steady_turn(m, 0.75 * 3.2, 0.0);
  ASSERT_TRUE(t.exists);
  const SteadyDemand calm = demand_of(t, otter_nominal(m), t.u, {});
  EXPECT_TRUE(steady_shortfalls(calm, tw).empty());
  const SteadyDemand pushed = demand_of(t, otter_nominal(m), t.u, {0.0, 0.0, 30.0});
  const double outer = 0.5 * pushed.tau_u + 0.5 * pushed.tau_r / tw.lever;
  ASSERT_GT(outer, 0.8 * tw.thrust_max());
  EXPECT_LE(pushed.tau_u, 0.8 * tw.bounding_box().tau_u_max);  // the box would pass it
  EXPECT_FALSE(steady_shortfalls(pushed, tw).empty());
}

TEST(PathFit, SeesTheFullCyberShipIIsSurgeDamping) {
  const Scenario s = load_scenario_text(
      "path: {type: straight}\nvessel: {preset: cybership2}\ncontroller: {type: aftc, u_d: 0.6}\n",
      "cs2");
  const auto w = path_fit_warnings(s);
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w[0].find("steady surge force 2.179 N exceeds 100 % of tau_u_max"), std::string::npos)
      << w[0];
}
