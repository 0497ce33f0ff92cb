// The end of a mission, its report and its track on a map (docs/paths.md, docs/outputs.md):
// path.end stop ends the run inside the last acceptance circle (mission_complete), duration: auto
// runs until then with a cap, a run that has not completed says so (mission_incomplete, exit 6);
// summary.json's report against the recorded rows; output.export's GeoJSON and GPX against the
// plan's latitudes and longitudes and the formats' structure.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"
#include "coxswain/experiment/run.hpp"
#include "coxswain/path/flat_earth.hpp"
#include "coxswain/scenario/scenario.hpp"

namespace {

using namespace coxswain;
namespace fs = std::filesystem;
using nlohmann::json;

double column(const Recorder& rec, std::size_t row, const char* name) {
  return rec.data()[row * rec.columns() + rec.column_index(name)];
}

// A mission stops by default: the run ends at the first period inside the last waypoint's
// acceptance circle, every waypoint reached, the desired speed braked towards 0 on the last leg.
TEST(MissionEnd, StopEndsTheRunInsideTheLastCircle) {
  const Scenario s = load_scenario("missions/harbour");
  ASSERT_TRUE(s.route.stop_at_end);
  const RunArtifacts run = run_scenario(s, "los-pid");
  const RunResult& r = run.result;
  ASSERT_EQ(r.status, RunStatus::mission_complete);
  EXPECT_TRUE(r.mission_complete);
  EXPECT_EQ(r.mission_time, r.t_end);
  EXPECT_LT(r.t_end, s.loop.duration);
  const auto& wps = std::get<PolylinePath>(s.path).waypoints();
  const double d = std::hypot(r.final_state.x - wps.back().x, r.final_state.y - wps.back().y);
  EXPECT_LE(d, s.route.acceptance_radius.back());
  for (const WaypointVisit& v : r.waypoints) EXPECT_TRUE(v.reached);
  EXPECT_EQ(r.metrics.mission_completed, 1.0);
  EXPECT_EQ(r.metrics.waypoints_reached, 5.0);
  EXPECT_EQ(r.metrics.waypoints_missed, 0.0);
  // The speed falls to 0 at the waypoint itself (SpeedProfile.StopAtTheEnd...): with a braking
  // distance u^2 / (2 a_down) below the 6 m radius, the vessel enters the circle at its leg speed.
  EXPECT_EQ(column(*run.recorder, run.recorder->rows() - 1, "u_d"), 1.0);
}

// path.end: continue keeps the last leg going to the duration (status ok).
TEST(MissionEnd, ContinueRunsToTheDuration) {
  const Scenario s = load_scenario("missions/harbour", {"path.end=continue"});
  const RunArtifacts run = run_scenario(s, "los-pid");
  EXPECT_EQ(run.result.status, RunStatus::ok);
  EXPECT_NEAR(run.result.t_end, s.loop.duration, 1e-9);
  EXPECT_TRUE(run.result.mission_complete);  // the last waypoint was still reached on the way
}

// duration: auto: the cap is 3 times the route's planned time at its legs' speeds plus 60 s, or
// duration_cap; a run cut by it ends mission_incomplete, and the CLI exits 6 and says so.
TEST(MissionEnd, DurationAutoRunsToTheEndWithinItsCap) {
  const Scenario s = load_scenario("missions/harbour", {"duration=auto"});
  ASSERT_TRUE(s.duration_auto);
  const auto& wps = std::get<PolylinePath>(s.path).waypoints();
  double planned = 0.0;
  for (std::size_t k = 0; k + 1 < wps.size(); ++k) {
    const double v = s.route.leg_speed[k] > 0.0 ? s.route.leg_speed[k] : s.controller.u_d;
    planned += std::hypot(wps[k + 1].x - wps[k].x, wps[k + 1].y - wps[k].y) / v;
  }
  EXPECT_NEAR(s.loop.duration, 3.0 * planned + 60.0, 1e-9);
  EXPECT_EQ(run_scenario(s, "los-pid").result.status, RunStatus::mission_complete);

  const Scenario cut = load_scenario("missions/harbour", {"duration=auto", "duration_cap=60"});
  EXPECT_EQ(cut.loop.duration, 60.0);
  const RunArtifacts r = run_scenario(cut, "los-pid");
  EXPECT_EQ(r.result.status, RunStatus::mission_incomplete);
  EXPECT_FALSE(r.result.mission_complete);
  EXPECT_TRUE(std::isnan(r.result.metrics.mission_time));
  EXPECT_EQ(r.result.metrics.mission_completed, 0.0);

  const fs::path dir = test::scratch_dir("mission_cut");
  const test::CliResult c = test::run_cli(
      "run missions/harbour --controller los-pid --set duration=auto --set duration_cap=60", dir);
  EXPECT_EQ(c.code, 6) << c.err;
  EXPECT_NE(c.out.find("status     mission_incomplete by t = 60.000 s (the duration_cap)"),
            std::string::npos)
      << c.out;
  fs::remove_all(dir);
}

TEST(MissionEnd, BadEndAndDurationInputIsLocated) {
  struct Case {
    std::string name;
    std::vector<std::string> sets;
    std::string key, phrase;
  };
  const std::vector<Case> cases = {
      {"auto on a line", {"duration=auto"}, "duration", "needs a waypoint or mission path"},
      {"cap without auto", {"duration_cap=50"}, "duration_cap", "applies to duration: auto only"},
      {"unknown end", {"path.end=halt"}, "path.end", "expected one of: stop, continue"},
      {"unknown export", {"output.export=[kml]"}, "output.export.0", "expected geojson or gpx"},
      {"export without origin",
       {"output.export=[geojson]"},
       "output.export",
       "needs a mission planned in them"},
  };
  for (const auto& c : cases) {
    try {
      load_scenario(c.name == "unknown end" ? "missions/harbour" : "paper/straight-weak", c.sets);
      ADD_FAILURE() << c.name << " accepted";
    } catch (const ScenarioError& e) {
      ASSERT_FALSE(e.issues().empty());
      EXPECT_EQ(e.issues()[0].key_path, c.key) << c.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.phrase), std::string::npos) << c.name << e.what();
    }
  }
}

// The report's distance and energy are the sums over the periods of the recorded rows (every
// period recorded): the true track's steps, and |tau_u u| + |tau_r r| h for a 3-DOF vessel
// without current (u_r = u).
TEST(MissionReport, DistanceAndEnergyAreTheSumsOverThePeriods) {
  const Scenario s = load_scenario("missions/harbour", {"output.record_every=1"});
  const RunArtifacts run = run_scenario(s, "los-pid");
  const Recorder& rec = *run.recorder;
  ASSERT_EQ(static_cast<long>(rec.rows()), run.result.periods);
  double distance = 0.0, energy = 0.0;
  for (std::size_t k = 0; k < rec.rows(); ++k) {
    if (k > 0)
      distance += std::hypot(column(rec, k, "x") - column(rec, k - 1, "x"),
                             column(rec, k, "y") - column(rec, k - 1, "y"));
    energy += (std::abs(column(rec, k, "tau_u") * column(rec, k, "u")) +
               std::abs(column(rec, k, "tau_r") * column(rec, k, "r"))) *
              s.loop.control_period;
  }
  EXPECT_NEAR(run.result.metrics.distance_sailed, distance, 1e-9 * distance);
  EXPECT_NEAR(run.result.metrics.energy, energy, 1e-9 * energy);
  // Sailed at least the route's length between the first and the last circle.
  EXPECT_GT(distance, 250.0);
  // Each waypoint's closest approach is no more than its acceptance radius once reached.
  for (std::size_t k = 0; k < run.result.waypoints.size(); ++k)
    EXPECT_LE(run.result.waypoints[k].closest, s.route.acceptance_radius[k]) << k;
}

/// Whether `p` is an RFC 7946 position: [longitude, latitude] in range.
bool position(const json& p) {
  return p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number() &&
         p[0].get<double>() >= -180.0 && p[0].get<double>() <= 180.0 &&
         p[1].get<double>() >= -90.0 && p[1].get<double>() <= 90.0;
}

// output.export: the GeoJSON is a FeatureCollection of RFC 7946 geometries (positions longitude
// first), the GPX well-formed GPX 1.1 (wpt, rte, trk in the schema's order); every waypoint comes
// back within 1 cm of the plan's latitude and longitude (.plan -> path -> GeoJSON).
TEST(TrackExport, GeoJsonAndGpxPutEveryWaypointBackWithinACentimetre) {
  // The harbour's waypoints, and the survey's: its transects as QGroundControl generated them.
  for (const std::string name : {"harbour", "survey"}) {
    SCOPED_TRACE(name);
    const fs::path dir = test::scratch_dir("track_export_" + name);
    const test::CliResult r =
        test::run_cli("run missions/" + name + " --controller los-pid --out '" +
                          (dir / "out").string() + "' --set 'output.export=[geojson, gpx]'",
                      dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const json plan = json::parse(
        test::slurp(std::string(COXSWAIN_SOURCE_DIR) + "/scenarios/missions/" + name + ".plan"));
    std::vector<GeoPoint> planned = {{plan["mission"]["plannedHomePosition"][0].get<double>(),
                                      plan["mission"]["plannedHomePosition"][1].get<double>()}};
    for (const auto& it : plan["mission"]["items"]) {
      const json& items =
          it["type"] == "ComplexItem" ? it["TransectStyleComplexItem"]["Items"] : json::array({it});
      for (const auto& simple : items)
        if (simple["command"] == 16)
          planned.push_back({simple["params"][4].get<double>(), simple["params"][5].get<double>()});
    }
    const FlatEarth f(planned.front());
    auto error_m = [&](const GeoPoint& a, const GeoPoint& b) {
      const NedPoint p = f.to_ned(a), q = f.to_ned(b);
      return std::hypot(p.x - q.x, p.y - q.y);
    };

    const json g = json::parse(test::slurp((dir / "out" / "track.geojson").string()));
    ASSERT_EQ(g["type"], "FeatureCollection");
    std::vector<GeoPoint> points;
    int lines = 0;
    for (const auto& feature : g["features"]) {
      ASSERT_EQ(feature["type"], "Feature");
      ASSERT_TRUE(feature["properties"].is_object());
      const json& geom = feature["geometry"];
      if (geom["type"] == "Point") {
        ASSERT_TRUE(position(geom["coordinates"])) << geom.dump();
        points.push_back(
            {geom["coordinates"][1].get<double>(), geom["coordinates"][0].get<double>()});
      } else {
        ASSERT_EQ(geom["type"], "LineString");
        ASSERT_GE(geom["coordinates"].size(), 2u);
        for (const auto& p : geom["coordinates"]) ASSERT_TRUE(position(p)) << p.dump();
        ++lines;
      }
    }
    EXPECT_EQ(lines, 2);  // the planned route and the sailed track
    ASSERT_EQ(points.size(), planned.size());
    for (std::size_t k = 0; k < planned.size(); ++k)
      EXPECT_LT(error_m(points[k], planned[k]), 0.01) << k;

    const std::string gpx = test::slurp((dir / "out" / "track.gpx").string());
    EXPECT_EQ(gpx.find("<gpx version=\"1.1\" creator=\"coxswain\" "
                       "xmlns=\"http://www.topografix.com/GPX/1/1\">"),
              gpx.find("<gpx"));
    const std::size_t wpt = gpx.rfind("<wpt "), rte = gpx.find("<rte>"), trk = gpx.find("<trk>");
    ASSERT_TRUE(wpt != std::string::npos && rte != std::string::npos && trk != std::string::npos);
    EXPECT_LT(wpt, rte);
    EXPECT_LT(rte, trk);
    std::size_t at = 0;
    for (std::size_t k = 0; k < planned.size(); ++k) {
      at = gpx.find("<wpt lat=\"", at);
      ASSERT_NE(at, std::string::npos);
      double lat = 0.0, lon = 0.0;
      ASSERT_EQ(std::sscanf(gpx.c_str() + at, "<wpt lat=\"%lf\" lon=\"%lf\"", &lat, &lon), 2);
      EXPECT_LT(error_m({lat, lon}, planned[k]), 0.01) << k;
      ++at;
    }
    if (std::system("command -v xmllint >/dev/null 2>&1") == 0) {
      EXPECT_EQ(
          std::system(("xmllint --noout '" + (dir / "out" / "track.gpx").string() + "'").c_str()),
          0);
    }
    fs::remove_all(dir);
  }
}

// A scenario in metres gains latitude and longitude from output.origin, and can be exported.
TEST(TrackExport, OriginGivesAMetricScenarioLatitudeAndLongitude) {
  const Scenario s = load_scenario(
      "paper/straight-weak", {"output.origin={lat: 59.9, lon: 10.7}", "output.export=[geojson]"});
  ASSERT_TRUE(s.loop.geodetic);
  EXPECT_EQ(s.loop.geodetic->origin().lat_deg, 59.9);
  const RunArtifacts run = run_scenario(s, "los-pid");
  EXPECT_EQ(run.track.size(), run.recorder->rows());
  EXPECT_EQ(run.path_points.size(), run.recorder->rows());
}

// The shipped survey (scenarios/missions/survey.yaml): a QGroundControl survey of a harbour basin,
// the Otter with GNSS-compass sensors and the navigation filter in a 0.2 m/s current, flown to
// completion by robust AFTC and by LOS-PID, the run ended at the last waypoint. Robust AFTC
// reaches every waypoint. LOS-PID, still converging 10 m after its turn out of the quay, passes
// the first transect's entry (waypoint 2) at its acceptance radius, 4 m (3.65-4.02 m over sensor
// seeds 1-6; 4.01 m with the scenario's): that one may be missed, every other is reached.
TEST(MissionSurvey, ShippedSurveyIsFlownToCompletionByRobustAftcAndLosPid) {
  const Scenario s = load_scenario("missions/survey");
  ASSERT_TRUE(s.mission);
  ASSERT_TRUE(s.truth.otter);
  EXPECT_TRUE(s.loop.sensors.enabled);
  EXPECT_EQ(s.controller.aftc.profile, AftcProfile::robust);
  EXPECT_TRUE(s.duration_auto);
  std::size_t generated = 0;
  for (const auto& src : s.mission->source)
    generated += src.find("/TransectStyleComplexItem/Items/") != std::string::npos;
  EXPECT_EQ(generated, 20u);  // five transects, each with its two turnarounds
  for (const char* controller : {"aftc", "los-pid"}) {
    SCOPED_TRACE(controller);
    const RunArtifacts run = run_scenario(s, controller);
    EXPECT_EQ(run.result.status, RunStatus::mission_complete);
    ASSERT_TRUE(run.result.navigation);  // the controller saw the filter's estimate
    const auto& visits = run.result.waypoints;
    ASSERT_EQ(visits.size(), 22u);
    for (std::size_t i = 0; i < visits.size(); ++i) {
      if (i == 2 && std::string(controller) == "los-pid") {
        EXPECT_LT(visits[i].closest, 4.25);
        continue;
      }
      EXPECT_TRUE(visits[i].reached) << "waypoint " << i;
    }
    EXPECT_LT(run.result.t_end, s.loop.duration);
  }
}

// Campaigns and the field battery take their columns from metric_list: the report's metrics are
// among them.
TEST(MissionReport, CampaignColumnsHoldTheReport) {
  std::vector<std::string> names;
  for (const auto& [name, v] : metric_list(Metrics{})) names.push_back(name);
  for (const char* m :
       {"distance_sailed", "energy", "mission_completed", "mission_time", "waypoints_missed"})
    EXPECT_NE(std::find(names.begin(), names.end(), m), names.end()) << m;
}

// What `coxswain plot` draws of the report in panel (a): every acceptance circle (centre and
// radius from summary.json), a cross on each missed waypoint, the report in the run's legend.
TEST(MissionReport, PlotDrawsTheCirclesTheMissedWaypointsAndTheReport) {
  const fs::path dir = test::scratch_dir("mission_plot");
  // guidance/harbour-sway with LOS: its fillet passes wp 1 outside the circle (docs/outputs.md).
  const test::CliResult r = test::run_cli(
      "run guidance/harbour-sway --controller los-pid --out '" + (dir / "out").string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const int rc = test::run_plot_probe(dir, R"(
fig = cp.panel_a_path(plt, [run], "probe")
out = {"circles": [], "missed": [], "labels": []}
for ln in fig.axes[0].get_lines():
    x, y = ln.get_xdata(), ln.get_ydata()
    if ln.get_gid() == "coxswain-acceptance-circle":
        out["circles"].append([float(numpy.mean(y[:-1])), float(numpy.mean(x[:-1])),
                               float(numpy.max(y) - numpy.mean(y[:-1]))])
    elif ln.get_gid() == "coxswain-missed-waypoint":
        out["missed"] += [[float(b), float(a)] for a, b in zip(x, y)]
    out["labels"].append(ln.get_label())
print(json.dumps(out))
)",
                                      dir / "out");
  if (rc == 77)
    GTEST_SKIP() << "/usr/bin/python3 with matplotlib and numpy is needed for the plot script";
  ASSERT_EQ(rc, 0);
  const json probe = json::parse(test::slurp((dir / "probe.json").string()));
  const json summary = json::parse(test::slurp((dir / "out" / "summary.json").string()));
  const json& wps = summary["waypoints"];
  ASSERT_EQ(probe["circles"].size(), wps.size());
  std::vector<std::array<double, 2>> missed;
  for (std::size_t k = 0; k < wps.size(); ++k) {
    const json& c = probe["circles"][k];
    EXPECT_NEAR(c[0].get<double>(), wps[k]["x"].get<double>(), 1e-9) << k;
    EXPECT_NEAR(c[1].get<double>(), wps[k]["y"].get<double>(), 1e-9) << k;
    // the 73-point circle's northmost vertex is its radius from the centre
    EXPECT_NEAR(c[2].get<double>(), wps[k]["acceptance_radius"].get<double>(), 1e-9) << k;
    if (!wps[k]["reached"].get<bool>())
      missed.push_back({wps[k]["x"].get<double>(), wps[k]["y"].get<double>()});
  }
  ASSERT_EQ(missed.size(), 1u);
  ASSERT_EQ(probe["missed"].size(), 1u);
  EXPECT_EQ(probe["missed"][0][0].get<double>(), missed[0][0]);
  EXPECT_EQ(probe["missed"][0][1].get<double>(), missed[0][1]);
  bool report = false;
  for (const auto& l : probe["labels"])
    report = report || l.get<std::string>().find("LOS-PID: 4/5 waypoints, complete at") == 0;
  EXPECT_TRUE(report) << probe["labels"].dump();
  fs::remove_all(dir);
}

// A .waypoints mission through the scenario loader and the CLI: bad input exits 2, located, and
// writes nothing.
TEST(ArduPilotWaypoints, ThroughTheCliBadInputExitsTwoAndWritesNothing) {
  const fs::path dir = test::scratch_dir("waypoints_bad");
  test::write_text(dir / "m.waypoints",
                   "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t63.44\t10.39\t0\t1\n"
                   "1\t0\t3\t16\t0\t4\t0\t0\t63.4405\t10.39\t0\t1\n2\t0\t3\t16\t0\t4\t0\n");
  test::write_text(dir / "s.yaml", "duration: 10\npath: {type: mission, file: m.waypoints}\n");
  const test::CliResult r = test::run_cli(
      "run '" + (dir / "s.yaml").string() + "' --out '" + (dir / "out").string() + "'", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("m.waypoints:4:1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected 12"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "out" / "timeseries.csv"));
  // The same file, well formed, is flown to completion.
  test::write_text(dir / "m.waypoints",
                   "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t63.44\t10.39\t0\t1\n"
                   "1\t0\t3\t16\t0\t4\t0\t0\t63.4405\t10.39\t0\t1\n");
  const test::CliResult ok = test::run_cli(
      "run '" + (dir / "s.yaml").string() + "' --controller los-pid --set duration=auto", dir);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.out.find("mission_complete"), std::string::npos) << ok.out;
  fs::remove_all(dir);
}

}  // namespace
