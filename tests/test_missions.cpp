// Missions (docs/paths.md): the WGS-84 flat-earth frame against published and hand-computed
// values, the QGroundControl plan and waypoint CSV readers, their bad input, the shipped example
// end to end (reach times, lat/lon and leg columns).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"
#include "coxswain/experiment/run.hpp"
#include "coxswain/metrics/waypoint_progress.hpp"
#include "coxswain/path/flat_earth.hpp"
#include "coxswain/scenario/mission_file.hpp"
#include "coxswain/scenario/scenario.hpp"

namespace {

using namespace coxswain;
namespace fs = std::filesystem;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// ------------------------------------------------------------------------- flat earth

// Lengths of one degree of latitude and of longitude on WGS-84, as tabulated (e.g. the table
// "length of a degree" of the NGA/NIMA ellipsoid, rounded to the metre): 0 deg 110 574 m and
// 111 320 m, 45 deg 111 132 m and 78 847 m, 60 deg 111 412 m and 55 800 m. The flat-earth map
// scales by R_M and R_N cos(mu0) at its origin, which are these lengths per radian.
TEST(FlatEarth, DegreeLengthsMatchThePublishedTable) {
  struct Row {
    double lat, m_per_deg_lat, m_per_deg_lon;
  };
  for (const Row& r :
       {Row{0.0, 110574.0, 111320.0}, Row{45.0, 111132.0, 78847.0}, Row{60.0, 111412.0, 55800.0}}) {
    const FlatEarth f({r.lat, 10.0});
    const NedPoint north = f.to_ned({r.lat + 1.0, 10.0});
    const NedPoint east = f.to_ned({r.lat, 11.0});
    EXPECT_NEAR(north.x, r.m_per_deg_lat, 1.0) << r.lat;
    EXPECT_NEAR(north.y, 0.0, 1e-9);
    EXPECT_NEAR(east.y, r.m_per_deg_lon, 1.0) << r.lat;
    EXPECT_NEAR(east.x, 0.0, 1e-9);
  }
}

// At 60 deg N, by hand from a = 6378137 m, f = 1/298.257223563: e^2 = 0.00669437999014,
// 1 - e^2 sin^2(60) = 0.99497921500739, R_N = 6 394 209.174 m, R_M = 6 383 453.857 m. 0.09 deg
// north is 10 027.106 m, 0.18 deg east 10 044.000 m (R_N cos 60 per radian): to 1 mm.
TEST(FlatEarth, TenKilometresAgainstHandComputedRadii) {
  const FlatEarth f({60.0, 5.0});
  EXPECT_NEAR(f.meridian_radius(), 6383453.857, 1e-3);
  EXPECT_NEAR(f.prime_vertical_radius(), 6394209.174, 1e-3);
  const NedPoint p = f.to_ned({60.09, 5.18});
  EXPECT_NEAR(p.x, 10027.106, 1e-3);
  EXPECT_NEAR(p.y, 10044.000, 1e-3);
  const NedPoint sw = f.to_ned({59.91, 4.82});  // the map is linear about the origin
  EXPECT_NEAR(sw.x, -10027.106, 1e-3);
  EXPECT_NEAR(sw.y, -10044.000, 1e-3);
}

// The inverse is exact: any point within 10 km comes back to 1 mm (here to 1e-6 m), on both
// hemispheres and across the antimeridian.
TEST(FlatEarth, RoundTripWithinTenKilometres) {
  for (const GeoPoint o : {GeoPoint{63.44, 10.39}, GeoPoint{-33.9, 151.2}, GeoPoint{0.0, 179.99},
                           GeoPoint{78.2, -15.6}}) {
    const FlatEarth f(o);
    for (int k = 0; k < 16; ++k) {
      const double bearing = k * 22.5 * kDeg;
      const NedPoint p{10000.0 * std::cos(bearing), 10000.0 * std::sin(bearing)};
      const NedPoint back = f.to_ned(f.to_geo(p));
      EXPECT_NEAR(back.x, p.x, 1e-6) << o.lat_deg << " " << k;
      EXPECT_NEAR(back.y, p.y, 1e-6) << o.lat_deg << " " << k;
      const GeoPoint g = f.to_geo(p);
      EXPECT_TRUE(g.lon_deg > -180.0 && g.lon_deg <= 180.0);
    }
  }
}

// What the flat-earth approximation costs: 0.09 deg of latitude north of 60 deg N is an exact
// meridian arc of 10 027.175 m (Simpson's rule on R_M(phi) below); the map gives 10 027.106 m,
// 6.9 cm short (R_M grows with latitude and the map holds it at the origin's value).
TEST(FlatEarth, ApproximationErrorAtTenKilometres) {
  auto r_m = [](double phi) {
    const double w = 1.0 - kWgs84E2 * std::sin(phi) * std::sin(phi);
    return kWgs84A * (1.0 - kWgs84E2) / std::pow(w, 1.5);
  };
  const int n = 1000;
  const double a = 60.0 * kDeg, b = 60.09 * kDeg, h = (b - a) / n;
  double sum = r_m(a) + r_m(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * r_m(a + i * h);
  const double arc = sum * h / 3.0;
  EXPECT_NEAR(arc, 10027.175, 1e-3);
  const double flat = FlatEarth({60.0, 0.0}).to_ned({60.09, 0.0}).x;
  EXPECT_NEAR(arc - flat, 0.0688, 5e-4);
}

TEST(FlatEarth, RefusesAPoleAsOrigin) {
  EXPECT_THROW(FlatEarth({90.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(FlatEarth({-91.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(FlatEarth({NAN, 0.0}), std::invalid_argument);
}

// ------------------------------------------------------------------------- .plan reader

std::string simple_item(int command, int frame, const std::string& params) {
  return "{\"type\": \"SimpleItem\", \"autoContinue\": true, \"command\": " +
         std::to_string(command) + ", \"frame\": " + std::to_string(frame) +
         ", \"params\": " + params + "}";
}

std::string plan_with(const std::vector<std::string>& items,
                      const std::string& home = "[63.44, 10.39, 0]") {
  std::string list;
  for (const auto& i : items) list += (list.empty() ? "" : ",\n") + i;
  return "{\"fileType\": \"Plan\", \"version\": 1, \"groundStation\": \"QGroundControl\",\n"
         "\"mission\": {\"version\": 2, \"plannedHomePosition\": " +
         home + ", \"items\": [\n" + list + "]}}";
}

std::string wp(double lat, double lon, double radius = 4.0, int frame = 3) {
  char p[160];
  std::snprintf(p, sizeof p, "[0, %.10g, 0, null, %.10g, %.10g, 0]", radius, lat, lon);
  return simple_item(16, frame, p);
}

std::string speed(double type, double v, double relative = 0.0) {
  char p[160];
  std::snprintf(p, sizeof p, "[%g, %g, -1, %g, 0, 0, 0]", type, v, relative);
  return simple_item(178, 2, p);
}

Mission read_plan(const std::string& text, std::vector<InputIssue>& issues,
                  std::optional<double> zero = std::nullopt) {
  return read_qgc_plan(text, "route.plan", zero, issues);
}

// The shipped example, by hand: R_M = 6 386 680.927 m, R_N cos(63.44 deg) = 2 857 810.8 m per
// radian at the origin; 0.0005 deg north = 55.734 m, 0.002 deg east = 99.817 m.
TEST(QgcPlan, ShippedExampleConvertsToHandComputedWaypoints) {
  const std::string text =
      test::slurp(std::string(COXSWAIN_SOURCE_DIR) + "/scenarios/missions/harbour.plan");
  std::vector<InputIssue> issues;
  const Mission m = read_plan(text, issues);
  ASSERT_TRUE(issues.empty()) << issues.front().to_string();
  ASSERT_EQ(m.waypoints.size(), 5u);  // home + 4 waypoints
  const double ex[] = {0.0, 55.734305, 55.734305, -22.293722, -39.014014};
  const double ey[] = {0.0, 0.0, 99.817292, 124.771615, 37.431484};
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(m.waypoints[k].x, ex[k], 1e-3) << k;
    EXPECT_NEAR(m.waypoints[k].y, ey[k], 1e-3) << k;
  }
  EXPECT_EQ(m.acceptance_radius, (std::vector<double>{4, 4, 4, 8, 6}));
  // Speed 1.5 after the first waypoint: from the leg leaving it on; 1.0 after the second.
  EXPECT_EQ(m.leg_speed, (std::vector<double>{0.0, 1.5, 1.0, 1.0}));
  EXPECT_EQ(m.source[0], "/mission/plannedHomePosition");
  EXPECT_EQ(m.source[3], "/mission/items/4");
  ASSERT_TRUE(m.frame);
  EXPECT_DOUBLE_EQ(m.frame->origin().lat_deg, 63.44);
}

// Every supported item: waypoints in each WGS-84 frame (0, 3, 5, 6, 10, 11), speed changes of
// type 0 and 1, a speed of -1 (no change), one before the first waypoint, a waypoint with radius
// 0 taking the scenario's default; a first waypoint at home starts the path.
TEST(QgcPlan, EverySupportedItem) {
  std::vector<InputIssue> issues;
  const Mission m = read_plan(
      plan_with({speed(0, 2.0), wp(63.44, 10.39, 3.0, 0), wp(63.441, 10.39, 4.0, 3), speed(1, -1),
                 wp(63.441, 10.391, 0.0, 5), speed(1, 0.5), wp(63.442, 10.391, 5.0, 6),
                 wp(63.442, 10.392, 6.0, 10), wp(63.443, 10.392, 7.0, 11)}),
      issues, 2.5);
  ASSERT_TRUE(issues.empty()) << issues.front().to_string();
  ASSERT_EQ(m.waypoints.size(), 6u);  // the first waypoint is home
  EXPECT_EQ(m.source[0], "/mission/items/1");
  EXPECT_EQ(m.acceptance_radius, (std::vector<double>{3, 4, 2.5, 5, 6, 7}));
  EXPECT_EQ(m.leg_speed, (std::vector<double>{2.0, 2.0, 0.5, 0.5, 0.5}));
}

// Unsupported items are all listed, in one issue, with their JSON pointers: nothing skipped.
TEST(QgcPlan, UnsupportedItemsAreListedInOneMessage) {
  std::vector<InputIssue> issues;
  read_plan(plan_with({wp(63.441, 10.39), simple_item(22, 3, "[0, 0, 0, null, 63.441, 10.39, 10]"),
                       "{\"type\": \"ComplexItem\", \"complexItemType\": \"StructureScan\"}",
                       simple_item(21, 3, "[0, 0, 0, null, 63.44, 10.39, 0]"),
                       simple_item(16, 3, "[5, 4, 0, null, 63.442, 10.39, 0]"), speed(2, 1.0),
                       wp(63.442, 10.391)}),
            issues);
  ASSERT_EQ(issues.size(), 1u);
  const std::string msg = issues[0].message;
  EXPECT_EQ(issues[0].key_path, "/mission/items");
  EXPECT_NE(msg.find("5 unsupported"), std::string::npos) << msg;
  for (const char* s : {"/mission/items/1 (command 22, MAV_CMD_NAV_TAKEOFF)",
                        "/mission/items/2 (ComplexItem 'StructureScan': a structure scan",
                        "/mission/items/3 (command 21, MAV_CMD_NAV_LAND)",
                        "/mission/items/4 (waypoint with a hold time of 5 s",
                        "/mission/items/5 (command 178 with speed type 2"})
    EXPECT_NE(msg.find(s), std::string::npos) << s << "\n" << msg;
}

struct BadPlan {
  std::string name, text, pointer, phrase;
};

TEST(QgcPlan, BadInputIsLocatedByJsonPointer) {
  const std::vector<BadPlan> cases = {
      {"no items", plan_with({}), "/mission/items", "non-empty list"},
      {"repeated waypoint", plan_with({wp(63.441, 10.39), wp(63.441, 10.39)}), "/mission/items/1",
       "repeats the waypoint before it (/mission/items/0)"},
      {"local frame", plan_with({wp(63.441, 10.39, 4.0, 1)}), "/mission/items/0/frame",
       "MAV_FRAME_LOCAL_NED"},
      {"zero radius", plan_with({wp(63.441, 10.39, 0.0)}), "/mission/items/0/params/1",
       "expected a radius > 0 m"},
      {"negative radius", plan_with({wp(63.441, 10.39, -2.0)}), "/mission/items/0/params/1",
       "expected a radius > 0 m"},
      {"latitude 91", plan_with({wp(91.0, 10.39)}), "/mission/items/0/params/4", "beyond +-90 deg"},
      {"home latitude -95", plan_with({wp(63.441, 10.39)}, "[-95, 10.39, 0]"),
       "/mission/plannedHomePosition/0", "beyond +-90 deg"},
      {"not a plan", "{\"fileType\": \"GeoFence\"}", "/fileType", "expected \"Plan\""},
      {"speed zero", plan_with({wp(63.441, 10.39), speed(1, 0.0), wp(63.442, 10.39)}),
       "/mission/items/1/params/1", "expected a speed > 0"},
      {"speed after the last waypoint", plan_with({wp(63.441, 10.39), speed(1, 2.0)}),
       "/mission/items/1", "changes no leg"},
  };
  for (const auto& c : cases) {
    std::vector<InputIssue> issues;
    read_plan(c.text, issues);
    ASSERT_FALSE(issues.empty()) << c.name;
    EXPECT_EQ(issues[0].file, "route.plan") << c.name;
    EXPECT_EQ(issues[0].key_path, c.pointer) << c.name << ": " << issues[0].to_string();
    EXPECT_NE(issues[0].message.find(c.phrase), std::string::npos)
        << c.name << ": " << issues[0].to_string();
  }
  // A JSON syntax error is located by line and column, in our words.
  std::vector<InputIssue> issues;
  read_plan("{\"fileType\": \"Plan\",\n  \"mission\": {,}}", issues);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].line, 2);
  EXPECT_EQ(issues[0].message.find("parse_error"), std::string::npos);
  EXPECT_NE(issues[0].message.find("JSON syntax error"), std::string::npos);
}

// ------------------------------------------------------------------------- CSV reader

TEST(WaypointCsv, MetresWithRadiusAndSpeed) {
  std::vector<InputIssue> issues;
  const Mission m = read_waypoint_csv(
      "# a test route\nx,y,acceptance_radius,speed\n0,0,,\n100,0,3,2.0\n100,50,,\n0,50,4,0.8\n",
      "route.csv", 5.0, issues);
  ASSERT_TRUE(issues.empty()) << issues.front().to_string();
  ASSERT_EQ(m.waypoints.size(), 4u);
  EXPECT_EQ(m.waypoints[2].x, 100.0);
  EXPECT_EQ(m.waypoints[2].y, 50.0);
  EXPECT_EQ(m.acceptance_radius, (std::vector<double>{5, 3, 5, 4}));
  EXPECT_EQ(m.leg_speed, (std::vector<double>{0.0, 2.0, 2.0}));
  EXPECT_EQ(m.pass, std::vector<int>(4, 1));
  EXPECT_FALSE(m.frame);
}

TEST(WaypointCsv, LatitudeLongitudeWithTheFirstAsOrigin) {
  std::vector<InputIssue> issues;
  const Mission m = read_waypoint_csv("lat,lon\n63.44,10.39\n63.4405,10.39\n63.4405,10.392\n",
                                      "r.csv", 5.0, issues);
  ASSERT_TRUE(issues.empty()) << issues.front().to_string();
  ASSERT_TRUE(m.frame);
  EXPECT_NEAR(m.waypoints[1].x, 55.734305, 1e-3);
  EXPECT_NEAR(m.waypoints[2].y, 99.817292, 1e-3);
}

TEST(WaypointCsv, BadInputIsLocatedByLineAndColumn) {
  struct Case {
    std::string text, phrase;
    int line, column;
  };
  for (const Case& c : {Case{"x,y\n0,0\n0,0\n", "repeats the waypoint before it (line 2)", 3, 1},
                        Case{"x,y\n0,0\n1,abc\n", "found 'abc'", 3, 3},
                        Case{"lat,lon\n63,10\n91,10\n", "beyond +-90 deg", 3, 1},
                        Case{"x,y,acceptance_radius\n0,0,0\n1,1,2\n", "radius > 0", 2, 5},
                        Case{"x,z\n0,0\n", "unknown column 'z'", 1, 3},
                        Case{"x,y\n0,0\n", "expected at least 2", 0, 0},
                        Case{"lat,lon\n# no waypoint\n", "found 0 waypoint(s)", 0, 0},
                        Case{"lat,lon\n63,10\n", "found 1 waypoint(s)", 0, 0}}) {
    std::vector<InputIssue> issues;
    read_waypoint_csv(c.text, "r.csv", 5.0, issues);
    ASSERT_FALSE(issues.empty()) << c.text;
    EXPECT_EQ(issues[0].line, c.line) << c.text << issues[0].to_string();
    EXPECT_EQ(issues[0].column, c.column) << c.text << issues[0].to_string();
    EXPECT_NE(issues[0].message.find(c.phrase), std::string::npos) << issues[0].to_string();
  }
}

// ------------------------------------------------------------------------- reach times

TEST(WaypointProgress, ReachedAtTheCircleMissedOnceTheControllerGoesOnWithoutIt) {
  // A straight route along x: the arc length is x, leg k runs from wp_k to wp_k+1.
  WaypointProgress p({{0, 0}, {10, 0}, {20, 0}, {30, 0}}, {1.0, 1.0, 2.0, 1.0});
  p.add(0.0, 0.5, 0.5, 0, 0.5);  // inside wp0 (0.71 m)
  p.add(1.0, 9.0, 0.0, 0, 9.0);  // 1 m from wp1: on the circle counts
  p.add(2.0, 15.0, 3.0, 1, 15.0);
  p.add(3.0, 20.0, 4.0, 2, 20.0);  // leg 2 begins; 4 m abeam wp2: still pending
  EXPECT_EQ(p.next(), 2u);
  p.add(4.0, 22.5, 4.0, 2, 22.5);  // 2.5 m along leg 2, past R_2 = 2 m: wp2 missed
  EXPECT_EQ(p.next(), 3u);
  p.add(5.0, 30.5, 0.0, 2, 30.5);
  const auto& v = p.visits();
  EXPECT_TRUE(v[0].reached);
  EXPECT_EQ(v[0].t, 0.0);
  EXPECT_TRUE(v[1].reached);
  EXPECT_EQ(v[1].t, 1.0);
  EXPECT_EQ(v[1].closest, 1.0);  // its window ran until wp2 was resolved
  EXPECT_FALSE(v[2].reached);
  EXPECT_EQ(v[2].closest, 4.0);
  EXPECT_TRUE(v[3].reached);
  EXPECT_EQ(v[3].t, 5.0);
  EXPECT_EQ(v[3].closest, 0.5);
  EXPECT_TRUE(p.complete());
}

TEST(WaypointProgress, AWaypointOnTheRouteTwiceCountsEachVisitInItsTurn) {
  // A square flown once and its first leg again: wp1 and wp5 are the same point.
  WaypointProgress p({{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}, {10, 0}},
                     std::vector<double>(6, 1.0));
  p.add(0.0, 0.0, 0.0, 0, 0.0);
  p.add(1.0, 10.0, 0.0, 1, 10.0);  // the first visit: wp1, not wp5
  EXPECT_TRUE(p.visits()[1].reached);
  EXPECT_FALSE(p.visits()[5].reached);
  EXPECT_FALSE(p.complete());
  p.add(2.0, 10.0, 10.0, 2, 20.0);
  p.add(3.0, 0.0, 10.0, 3, 30.0);
  p.add(4.0, 0.0, 0.0, 4, 40.0);
  p.add(5.0, 10.0, 0.0, 4, 50.0);  // the second visit
  EXPECT_TRUE(p.visits()[5].reached);
  EXPECT_EQ(p.visits()[5].t, 5.0);
  EXPECT_TRUE(p.complete());
}

// ------------------------------------------------------------------------- scenarios

// A relative mission file resolves against the scenario's folder, wherever the tool runs from.
TEST(MissionScenario, RelativeFileResolvesAgainstTheScenarioFolder) {
  const fs::path dir = test::scratch_dir("mission_rel");
  fs::create_directories(dir / "sub");
  test::write_text(dir / "sub" / "route.csv", "x,y\n0,0\n50,0\n50,50\n");
  test::write_text(dir / "sub" / "s.yaml",
                   "duration: 10\npath: {type: mission, file: route.csv, corner_radius: 5}\n");
  const Scenario s = load_scenario_file((dir / "sub" / "s.yaml").string());
  ASSERT_TRUE(s.mission);
  EXPECT_EQ(std::get<PolylinePath>(s.path).waypoints().size(), 3u);
  EXPECT_EQ(s.route.acceptance_radius, (std::vector<double>{5, 5, 5}));
  fs::remove_all(dir);
}

// The shipped example end to end: every waypoint reached in order, the CSV's lat/lon of the true
// position and its active leg; summary.json lists the reach times.
TEST(MissionScenario, ShippedHarbourMissionReachesEveryWaypoint) {
  const fs::path dir = test::scratch_dir("mission_harbour");
  const test::CliResult r =
      test::run_cli("run missions/harbour --out '" + (dir / "out").string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(test::slurp((dir / "out" / "summary.json").string()));
  const auto& wps = summary["waypoints"];
  ASSERT_EQ(wps.size(), 5u);
  double last = -1.0;
  for (const auto& w : wps) {
    EXPECT_TRUE(w["reached"].get<bool>()) << w.dump();
    EXPECT_GT(w["t"].get<double>(), last);
    last = w["t"].get<double>();
  }
  EXPECT_TRUE(summary["missed"].empty());
  EXPECT_EQ(wps[3]["source"], "/mission/items/4");
  const std::string csv = test::slurp((dir / "out" / "timeseries.csv").string());
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",leg,u_d,lat,lon"), std::string::npos) << header;
  // The vessel starts at home, (0, 0): the first row's lat, lon are the origin's.
  const std::string row0 =
      csv.substr(header.size() + 1, csv.find('\n', header.size() + 1) - header.size() - 1);
  EXPECT_NE(row0.find(",63.44,10.39"), std::string::npos) << row0;
  fs::remove_all(dir);
}

// Bad mission input through the CLI: exit 2, the plan's JSON pointer in the message, nothing
// written.
TEST(MissionScenario, BadPlanExitsTwoAndWritesNothing) {
  const fs::path dir = test::scratch_dir("mission_bad");
  test::write_text(dir / "route.plan", plan_with({wp(63.441, 10.39), wp(63.441, 10.39)}));
  test::write_text(dir / "s.yaml", "duration: 10\npath: {type: mission, file: route.plan}\n");
  const test::CliResult r = test::run_cli(
      "run '" + (dir / "s.yaml").string() + "' --out '" + (dir / "out").string() + "'", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("route.plan: /mission/items/1: repeats the waypoint"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "out" / "timeseries.csv"));
  fs::remove_all(dir);
}

TEST(MissionScenario, AftcRefusesLawsItsDerivationDoesNotCover) {
  EXPECT_EQ(load_scenario("paper/straight-weak", {"controller.aftc.guidance.law=ialos"})
                .controller.aftc.law.guidance_law,
            AftcGuidanceLaw::ialos);
  EXPECT_EQ(load_scenario("paper/straight-weak", {"controller.aftc.guidance.law=los"})
                .controller.aftc.law.guidance_law,
            AftcGuidanceLaw::los);
  for (const char* law : {"ilos", "alos"}) {
    try {
      load_scenario("paper/straight-weak", {std::string("controller.aftc.guidance.law=") + law});
      ADD_FAILURE() << law << " accepted";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("AFTC takes law ialos or los only"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
