// Table-driven bad-input suite: each bad scenario file or override gives exit code 2, a message
// naming the file, the key path and what was expected, and no output files.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_helpers.hpp"

using namespace coxswain::test;
namespace fs = std::filesystem;

namespace {

// A small valid scenario; each case replaces or appends lines.
const char* kBase = R"(name: base
duration: 5
control_period: 0.01
vessel:
  preset: paper-usv
initial_state:
  x: 0
  y: 5
path:
  type: straight
  heading_deg: 45
controller:
  type: los-pid
)";

struct BadCase {
  const char* label;
  std::string yaml;                    // file content ("" = use kBase)
  std::string extra_args;              // e.g. --set ...
  int code;                            // expected exit code
  std::vector<std::string> fragments;  // each must appear in stderr
};

std::string base_with(const std::string& tail) {
  return std::string(kBase) + tail;
}

std::vector<BadCase> cases() {
  return {
      {"yaml syntax", "duration: [1, 2\n", "", 2, {"YAML syntax error", ":2:"}},
      {"root is a list", "- 1\n- 2\n", "", 2, {"expected a map"}},
      {"unknown top key",
       base_with("duraton: 5\n"),
       "",
       2,
       {"unknown key 'duraton'", "did you mean 'duration'", ":14:"}},
      {"duration not a number",
       base_with("output:\n  settling_band: abc\n"),
       "",
       2,
       {"output.settling_band", "found 'abc', expected a number"}},
      {"negative duration", "duration: -1\n", "", 2, {"duration", "expected a number > 0", ":1:"}},
      {"zero control period",
       "control_period: 0\n",
       "",
       2,
       {"control_period", "expected a number in (0, 10)"}},
      {"duration below period",
       "duration: 0.001\ncontrol_period: 0.01\n",
       "",
       2,
       {"duration", "at least control_period"}},
      {"zero mass",
       base_with("  m11: 0\n").replace(0, 0, ""),
       "",
       2,
       {}},  // placeholder replaced below
      {"vessel preset typo",
       "vessel:\n  preset: paper-usb\n",
       "",
       2,
       {"vessel.preset", "did you mean 'paper-usv'"}},
      {"vessel is a scalar", "vessel: big\n", "", 2, {"vessel", "expected a map"}},
      {"negative mass",
       "vessel:\n  m22: -3\n",
       "",
       2,
       {"vessel.m22", "found '-3'", "expected a number > 0", "kg"}},
      {"zero damping", "vessel:\n  d33: 0\n", "", 2, {"vessel.d33", "expected a number > 0"}},
      {"tau_u limits equal",
       "vessel:\n  limits:\n    tau_u_min: 10\n    tau_u_max: 10\n",
       "",
       2,
       {"vessel.limits.tau_u_min", "must be < tau_u_max"}},
      {"tau_r limits inverted",
       "vessel:\n  limits:\n    tau_r_min: 5\n    tau_r_max: -5\n",
       "",
       2,
       {"vessel.limits.tau_r_min", "must be < tau_r_max"}},
      {"deviation at -1",
       "vessel:\n  deviation:\n    k_u: -1\n",
       "",
       2,
       {"vessel.deviation.k_u", "expected a number > -1"}},
      {"unknown limits key",
       "vessel:\n  limits:\n    tau_max: 3\n",
       "",
       2,
       {"vessel.limits.tau_max", "unknown key"}},
      {"initial psi not finite",
       "initial_state:\n  psi_deg: .nan\n",
       "",
       2,
       {"initial_state.psi_deg", "finite"}},
      {"initial x infinite", "initial_state:\n  x: .inf\n", "", 2, {"initial_state.x", "finite"}},
      {"initial state typo",
       "initial_state:\n  yy: 3\n",
       "",
       2,
       {"initial_state.yy", "did you mean 'y'", "expected one of: x, y, psi_deg, u, v, r\n"}},
      {"path type typo",
       "path:\n  type: straigth\n",
       "",
       2,
       {"path.type", "did you mean 'straight'"}},
      {"circle radius zero",
       "path:\n  type: circle\n  radius: 0\n",
       "",
       2,
       {"path.radius", "expected a number > 0"}},
      {"circle radius negative",
       "path:\n  type: circle\n  radius: -5\n",
       "",
       2,
       {"path.radius", "found '-5'"}},
      {"circle direction",
       "path:\n  type: circle\n  direction: left\n",
       "",
       2,
       {"path.direction", "clockwise, counterclockwise"}},
      {"sine wavelength zero",
       "path:\n  type: sine\n  wavelength: 0\n",
       "",
       2,
       {"path.wavelength", "> 0"}},
      {"waypoints repeated",
       "path:\n  type: waypoints\n  points: [[0, 0], [10, 0], [10, 0], [20, 5]]\n",
       "",
       2,
       {"path.points", "zero-length leg"}},
      {"waypoints single",
       "path:\n  type: waypoints\n  points: [[0, 0]]\n",
       "",
       2,
       {"path.points", "at least 2 waypoints"}},
      {"waypoints not a list",
       "path:\n  type: waypoints\n  points: 7\n",
       "",
       2,
       {"path.points", "expected a list of [x, y] waypoints"}},
      {"waypoint one number",
       "path:\n  type: waypoints\n  points: [[0, 0], [1]]\n",
       "",
       2,
       {"path.points.1", "expected [x, y]"}},
      {"waypoint text",
       "path:\n  type: waypoints\n  points: [[0, 0], [a, 2]]\n",
       "",
       2,
       {"path.points.1.0", "found 'a', expected a number"}},
      {"waypoints reversal",
       "path:\n  type: waypoints\n  points: [[0, 0], [10, 0], [0, 0]]\n",
       "",
       2,
       {"path.points", "reverses"}},
      {"corner radius negative",
       "path:\n  type: waypoints\n  points: [[0, 0], [10, 0]]\n  corner_radius: -1\n",
       "",
       2,
       {"path.corner_radius", ">= 0"}},
      {"integrator typo", "integrator: rk5\n", "", 2, {"integrator.method", "did you mean 'rk4'"}},
      {"substeps zero",
       "integrator:\n  method: rk4\n  substeps: 0\n",
       "",
       2,
       {"integrator.substeps", "an integer in [1, 10000]"}},
      {"substeps fractional",
       "integrator:\n  substeps: 1.5\n",
       "",
       2,
       {"integrator.substeps", "found '1.5'"}},
      {"disturbance preset typo",
       "environment:\n  disturbance:\n    preset: paper-weakk\n",
       "",
       2,
       {"environment.disturbance.preset", "did you mean 'paper-weak'"}},
      {"disturbance terms not list",
       "environment:\n  disturbance:\n    u:\n      terms: 3\n",
       "",
       2,
       {"environment.disturbance.u.terms", "expected a list"}},
      {"disturbance term typo",
       "environment:\n  disturbance:\n    r:\n      terms:\n        - {amplitud: 1, omega: 0.1}\n",
       "",
       2,
       {"environment.disturbance.r.terms.0.amplitud", "did you mean 'amplitude'"}},
      {"negative omega",
       "environment:\n  disturbance:\n    v:\n      terms:\n        - {amplitude: 1, omega: "
       "-0.1}\n",
       "",
       2,
       {"terms.0.omega", ">= 0"}},
      {"phase twice",
       "environment:\n  disturbance:\n    v:\n      terms:\n        - {amplitude: 1, omega: 0.1, "
       "phase: 1, phase_deg: 3}\n",
       "",
       2,
       {"environment.disturbance.v.terms.0", "not both"}},
      {"too many terms",
       "environment:\n  disturbance:\n    u:\n      terms: [{amplitude: 1}, {amplitude: 1}, "
       "{amplitude: 1}, {amplitude: 1}, {amplitude: 1}, {amplitude: 1}, {amplitude: 1}, "
       "{amplitude: 1}, {amplitude: 1}]\n",
       "",
       2,
       {"too many terms: at most 8"}},
      {"controller type",
       "controller:\n  type: pid\n",
       "",
       2,
       {"controller.type", "aftc, annc, los-pid"}},
      {"zero u_d", "controller:\n  u_d: 0\n", "", 2, {"controller.u_d", "> 0", "m/s"}},
      {"aftc negative gain",
       "controller:\n  aftc:\n    k_psi: -1\n",
       "",
       2,
       {"controller.aftc.k_psi", "found '-1'"}},
      {"aftc unknown gain",
       "controller:\n  aftc:\n    k_phi: 3\n",
       "",
       2,
       {"controller.aftc.k_phi", "did you mean 'k_psi'"}},
      {"annc unknown gain",
       "controller:\n  annc:\n    k_zzz: 3\n",
       "",
       2,
       {"controller.annc.k_zzz", "unknown key"}},
      {"los-pid lookahead",
       "controller:\n  los_pid:\n    guidance:\n      Delta: 0\n",
       "",
       2,
       {"controller.los_pid.guidance.Delta", "> 0"}},
      {"los-pid guidance law",
       "controller:\n  los_pid:\n    guidance:\n      law: pid\n",
       "",
       2,
       {"controller.los_pid.guidance.law", "los, ilos, alos, ialos"}},
      {"los-pid waypoint reference on a straight path",
       "controller:\n  los_pid:\n    guidance:\n      reference: waypoints\n",
       "",
       2,
       {"controller.los_pid.guidance.reference", "needs a path of type waypoints"}},
      {"los-pid ialos with a speed-dependent look-ahead",
       "controller:\n  los_pid:\n    guidance:\n      law: ialos\n      lookahead_time: 2\n",
       "",
       2,
       {"controller.los_pid.guidance", "lookahead_time must be 0 for law ialos"}},
      {"aftc beta source",
       "controller:\n  aftc:\n    beta_source: guess\n",
       "",
       2,
       {"controller.aftc.beta_source", "estimate"}},
      {"aftc flag",
       "controller:\n  aftc:\n    use_fcdo: maybe\n",
       "",
       2,
       {"controller.aftc.use_fcdo", "true or false"}},
      {"record_every zero",
       "output:\n  record_every: 0\n",
       "",
       2,
       {"output.record_every", "an integer"}},
      {"stream not bool",
       "output:\n  stream: perhaps\n",
       "",
       2,
       {"output.stream", "true or false"}},
      {"bounds negative",
       "output:\n  bounds:\n    max_speed: -1\n",
       "",
       2,
       {"output.bounds.max_speed", "> 0"}},
      // sensors (docs/scenarios.md): rates within (0, 1/control_period], latency >= 0, noise >= 0
      {"sensor rate above control rate",
       "sensors:\n  gnss:\n    rate: 200\n",
       "",
       2,
       {"sensors.gnss.rate", "found '200'", "expected a number in (0, 100] (Hz)", ":3:"}},
      {"sensor rate zero",
       "sensors:\n  heading:\n    rate: 0\n",
       "",
       2,
       {"sensors.heading.rate", "expected a number > 0"}},
      {"sensor rate negative",
       "sensors:\n  velocity:\n    rate: -5\n",
       "",
       2,
       {"sensors.velocity.rate", "found '-5'"}},
      {"preset rate above control rate",
       "control_period: 0.5\nsensors:\n  preset: gnss-compass\n",
       "",
       2,
       {"sensors.gnss.rate", "from sensors.preset", "(0, 2]", ":3:"}},
      {"sensor rate via --set",
       kBase,
       "--set sensors.yaw_rate.rate=1000",
       2,
       {"sensors.yaw_rate.rate", "from --set"}},
      {"sensor latency negative",
       "sensors:\n  gnss:\n    latency: -0.1\n",
       "",
       2,
       {"sensors.gnss.latency", "found '-0.1'", "expected a number in [0, 60] (s)"}},
      {"sensor noise negative",
       "sensors:\n  velocity:\n    noise_sd: -0.1\n",
       "",
       2,
       {"sensors.velocity.noise_sd", "expected a number >= 0", "m/s"}},
      {"heading noise negative in degrees",
       "sensors:\n  heading:\n    noise_sd_deg: -1\n",
       "",
       2,
       {"sensors.heading.noise_sd_deg", "[0, 1000000] (deg)"}},
      {"heading noise twice",
       "sensors:\n  heading:\n    noise_sd: 0.01\n    noise_sd_deg: 0.5\n",
       "",
       2,
       {"sensors.heading.noise_sd_deg", "not both"}},
      {"bias random walk negative",
       "sensors:\n  gnss:\n    bias_random_walk: -0.01\n",
       "",
       2,
       {"sensors.gnss.bias_random_walk", ">= 0"}},
      {"dropout above one",
       "sensors:\n  gnss:\n    dropout_probability: 1.5\n",
       "",
       2,
       {"sensors.gnss.dropout_probability", "[0, 1]"}},
      {"outage inverted",
       "sensors:\n  gnss:\n    outages: [[5, 2]]\n",
       "",
       2,
       {"sensors.gnss.outages.0", "0 <= start < end"}},
      {"outage not a pair",
       "sensors:\n  gnss:\n    outages: [3]\n",
       "",
       2,
       {"sensors.gnss.outages.0", "expected [start, end]"}},
      {"sensor preset typo",
       "sensors:\n  preset: gnss-compas\n",
       "",
       2,
       {"sensors.preset", "did you mean 'gnss-compass'"}},
      {"sensor seed negative",
       "sensors:\n  seed: -1\n",
       "",
       2,
       {"sensors.seed", "expected an integer in [0, 18446744073709551615]"}},
      {"sensor channel typo",
       "sensors:\n  gps:\n    rate: 5\n",
       "",
       2,
       {"sensors.gps", "unknown key", "did you mean 'gnss'"}},
      {"description list", "description: [1, 2]\n", "", 2, {"description", "expected a text"}},
      {"set without value", kBase, "--set duration", 2, {"expected KEY=VALUE"}},
      {"set unknown key",
       kBase,
       "--set initial_state.q=1",
       2,
       {"initial_state.q", "unknown key", "from --set"}},
      {"set not a number",
       kBase,
       "--set initial_state.y=abc",
       2,
       {"initial_state.y", "found 'abc'", "from --set"}},
      {"mass matrix not positive definite",
       "vessel:\n  preset: paper-usv\n  m23: 200\n",
       "",
       2,
       {"vessel.m23", "not positive definite", "m22 m33", ":3:"}},
      {"active quadratic damping",
       "vessel:\n  preset: cybership2\n  d22_v: -1\n",
       "",
       2,
       {"vessel.d22_v", "expected a number >= 0", ":3:"}},
      {"otter with a 3-DOF key",
       "vessel:\n  preset: otter\n  m11: 100\n",
       "",
       2,
       {"vessel.m11", "6-DOF model", ":3:"}},
      {"negative current speed",
       "vessel:\n  preset: otter\nenvironment:\n  current:\n    speed: -0.3\n",
       "",
       2,
       {"environment.current.speed", "expected a number >= 0", ":5:"}},
      {"negative current speed on a 3-DOF vessel",
       "environment:\n  current:\n    speed: -0.1\n",
       "",
       2,
       {"environment.current.speed", "expected a number >= 0", ":3:"}},
      {"shaft speeds on a vessel without propellers",
       "controller:\n  type: open-loop\n  open_loop:\n    n1: {constant: 50}\n",
       "",
       2,
       {"controller.open_loop.n1", "twin propellers", ":4:"}},
      {"open-loop step without its value",
       "controller:\n  type: open-loop\n  open_loop:\n    tau_u: {steps: [[5]]}\n",
       "",
       2,
       {"controller.open_loop.tau_u.steps.0", "expected [t, delta]", ":4:"}},
      // Wind and waves: each located at its key, nothing written.
      {"negative wind speed",
       "vessel:\n  preset: otter\nenvironment:\n  wind:\n    speed: -3\n",
       "",
       2,
       {"environment.wind.speed", "expected a number >= 0", ":5:"}},
      {"negative wave height",
       "vessel:\n  preset: wam-v\nenvironment:\n  waves:\n    hs: -0.5\n    tp: 3\n",
       "",
       2,
       {"environment.waves.hs", "expected a number >= 0", ":5:"}},
      {"negative peak period",
       "vessel:\n  preset: wam-v\nenvironment:\n  waves:\n    hs: 0.5\n    tp: -3\n",
       "",
       2,
       {"environment.waves.tp", "expected a number >= 0", ":6:"}},
      {"peak period outside the spectrum's range",
       "vessel:\n  preset: wam-v\nenvironment:\n  waves:\n    hs: 1.0\n    tp: 8\n",
       "",
       2,
       {"environment.waves.tp", "outside the jonswap spectrum's valid range", ":6:"}},
      {"unknown spectrum",
       "vessel:\n  preset: wam-v\nenvironment:\n  waves:\n    hs: 0.5\n    tp: 3\n"
       "    spectrum: bretschneider\n",
       "",
       2,
       {"environment.waves.spectrum", "bretschneider", ":7:"}},
      {"unknown spreading",
       "vessel:\n  preset: wam-v\nenvironment:\n  waves:\n    hs: 0.5\n    tp: 3\n"
       "    spreading: cos2s\n",
       "",
       2,
       {"environment.waves.spreading", "cos2s", ":7:"}},
      {"unknown weather preset",
       "vessel:\n  preset: otter\nenvironment:\n  weather: storm\n",
       "",
       2,
       {"environment.weather", "expected a weather preset", ":4:"}},
      {"wind on a vessel with no areas",
       "environment:\n  wind:\n    speed: 5\n",
       "",
       2,
       {"environment.wind.speed", "no wind data", ":3:"}},
      {"weather on a vessel with no length",
       "environment:\n  weather: breeze\n",
       "",
       2,
       {"environment.weather", "vessel's length", ":2:"}},
      {"waves on a vessel with no hull",
       "vessel:\n  preset: cybership2\nenvironment:\n  waves:\n    hs: 0.05\n    tp: 1\n",
       "",
       2,
       {"environment.waves.hs", "hull is not described", ":5:"}},
      {"gusts without a time constant",
       "vessel:\n  preset: otter\nenvironment:\n  wind:\n    speed: 3\n    gusts:\n"
       "      std: 0.5\n",
       "",
       2,
       {"environment.wind.gusts.time_constant", "correlation time", ":6:"}},
      {"unknown Blendermann ship type",
       "vessel:\n  preset: otter\n  wind:\n    ship_type: speedboat\n",
       "",
       2,
       {"vessel.wind.ship_type", "did you mean 'speed-boat'", ":4:"}},
      {"limits on the wam-v",
       "vessel:\n  preset: wam-v\n  limits:\n    tau_u_max: 100\n",
       "",
       2,
       {"vessel.limits", "two propellers", ":3:"}},
      {"current variation without a time constant",
       "environment:\n  current:\n    speed: 0.3\n    variation:\n      time_constant: 0\n",
       "",
       2,
       {"environment.current.variation.time_constant", "expected a number > 0", ":5:"}},
      {"current mean outside its bounds",
       "environment:\n  current:\n    speed: 0.3\n    variation:\n      time_constant: 60\n"
       "      speed_max: 0.2\n",
       "",
       2,
       {"environment.current.variation.speed_max", "must lie in [speed_min, speed_max]", ":6:"}},
      {"zero propeller time constant",
       "vessel:\n  preset: otter\n  otter:\n    propeller_time_constant: 0\n",
       "",
       2,
       {"vessel.otter.propeller_time_constant", "expected a number > 0", ":4:"}},
      {"zero propeller rate limit",
       "vessel:\n  preset: otter\n  otter:\n    propeller_rate_limit: 0\n",
       "",
       2,
       {"vessel.otter.propeller_rate_limit", "found '0', expected a number > 0", ":4:"}},
      {"negative propeller rate limit",
       "vessel:\n  preset: otter\n  otter:\n    propeller_rate_limit: -50\n",
       "",
       2,
       {"vessel.otter.propeller_rate_limit", "found '-50', expected a number > 0", ":4:"}},
      {"set through a value",
       kBase,
       "--set duration.x=1",
       2,
       {"--set duration.x", "holds a value"}},
      {"set bad index",
       "path:\n  type: waypoints\n  points: [[0, 0], [10, 0]]\n",
       "--set path.points.7.0=1",
       2,
       {}},
      {"controller option", kBase, "--controller xyz", 2, {"controller"}},
  };
}

}  // namespace

TEST(BadInput, EachCaseGivesExit2AMessageAndNoOutput) {
  const fs::path work = scratch_dir("bad_input");
  auto all = cases();
  all[7] = {"zero mass",
            "vessel:\n  m11: 0\n",
            "",
            2,
            {"vessel.m11", "found '0', expected a number > 0", ":2:"}};
  all.back().fragments = {"--controller"};
  all[all.size() - 2].fragments = {"not an index"};
  ASSERT_GE(all.size(), 40u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const BadCase& c = all[i];
    SCOPED_TRACE(c.label);
    const fs::path file = work / ("case" + std::to_string(i) + ".yaml");
    write_text(file, c.yaml);
    const fs::path out = work / ("out" + std::to_string(i));
    const CliResult r =
        run_cli("run '" + file.string() + "' --out '" + out.string() + "' " + c.extra_args, work);
    EXPECT_EQ(r.code, c.code) << r.err;
    if (c.extra_args.rfind("--controller", 0) != 0) {
      EXPECT_NE(r.err.find(file.string()), std::string::npos)
          << "message must name the file: " << r.err;
    }
    for (const auto& f : c.fragments)
      EXPECT_NE(r.err.find(f), std::string::npos) << "missing '" << f << "' in: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << "no output may be created for bad input";
  }
}

TEST(BadInput, MissingFileAndUnknownShippedName) {
  const fs::path work = scratch_dir("bad_names");
  CliResult r = run_cli("run /nonexistent/scenario.yaml", work);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent/scenario.yaml"), std::string::npos);
  EXPECT_NE(r.err.find("no such file"), std::string::npos);
  r = run_cli("run paper/straight-wek", work);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("did you mean 'paper/straight-weak'"), std::string::npos) << r.err;
  r = run_cli("compare paper/straight-weak --controllers aftc,foo", work);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown controller 'foo'"), std::string::npos) << r.err;
}

TEST(BadInput, ValidateReportsEveryErrorAtOnce) {
  const fs::path work = scratch_dir("validate_all");
  const fs::path file = work / "three.yaml";
  write_text(file, "duration: -1\nvessel:\n  m11: 0\npath:\n  type: circle\n  radius: -2\n");
  const CliResult r = run_cli("validate '" + file.string() + "'", work);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(file.string() + ":1:11: duration"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(file.string() + ":3:8: vessel.m11"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(file.string() + ":6:11: path.radius"), std::string::npos) << r.err;
}

TEST(BadInput, ValidAndShippedScenariosValidate) {
  const fs::path work = scratch_dir("validate_ok");
  for (const char* name :
       {"paper/straight-weak", "paper/curve-weak", "paper/straight-strong", "paper/curve-strong"}) {
    const CliResult r = run_cli(std::string("validate ") + name, work);
    EXPECT_EQ(r.code, 0) << name << ": " << r.err;
    const fs::path file =
        fs::path(COXSWAIN_SOURCE_DIR) / "scenarios" / (std::string(name) + ".yaml");
    EXPECT_EQ(run_cli("validate '" + file.string() + "'", work).code, 0) << file;
  }
}
