// Property tests of the Controller contract, the same for every controller type (aftc, annc,
// los-pid), each built with make_controller() from a loaded scenario exactly as the CLI builds it:
//   * every command is finite for every measurement, and saturate() puts it inside the limits;
//   * a non-finite measurement returns Controller::safe_command() (zero clamped into the limits)
//     and raises fault(); it leaves no trace: the commands that follow are bit for bit those of a
//     twin controller that never saw it;
//   * plausible measurements never raise fault();
//   * guidance outputs and recorded signals stay finite, psi_d stays in (-pi, pi];
//   * extreme gains end a short closed-loop run as ok or diverged, with a finite record;
//   * a degenerate path (zero or vanishing radius) gives finite commands.
// The controllers' own unit tests (test_aftc.cpp, test_annc.cpp) check their equations; these
// tests check only the contract, with thousands of random and adversarial measurements.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "cli_helpers.hpp"
#include "coxswain/control/los_pid.hpp"
#include "coxswain/core/math.hpp"
#include "coxswain/experiment/run.hpp"
#include "coxswain/guidance/ialos.hpp"
#include "coxswain/guidance/path_frame.hpp"
#include "coxswain/scenario/scenario.hpp"

using namespace coxswain;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDenormal = std::numeric_limits<double>::denorm_min();

const char* const kTypes[] = {"aftc", "annc", "los-pid"};
const char* const kScenarios[] = {"paper/straight-weak", "paper/curve-strong"};

/// What a measurement generator produces, from harmless to hostile.
enum class Kind {
  on_path,     // near the path at cruise speed
  off_path,    // up to 1 km away, any heading, plausible speeds
  zero_speed,  // at rest (U = 0), anywhere nearby
  far,         // 1e4 .. 1e6 m away, speeds up to 1e3 m/s: implausible but representable
  huge,        // 1e12 .. 1e300 in any field
  tiny,        // denormals and signed zeros
  nonfinite,   // one or more fields NaN or +-inf
  kCount
};

bool plausible(Kind k) {
  return k == Kind::on_path || k == Kind::off_path || k == Kind::zero_speed;
}

bool finite(const Measurement& m) {
  return std::isfinite(m.t) && std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.psi) &&
         std::isfinite(m.u) && std::isfinite(m.v) && std::isfinite(m.r);
}

class Generator {
 public:
  Generator(const Path& path, std::uint64_t seed) : path_(path), rng_(seed) {}

  Measurement draw(Kind kind, double t) {
    Measurement m;
    m.t = t;
    const double theta = 200.0 * unit01();
    const PathPoint p = evaluate(path_, theta);
    const double course = std::atan2(p.dy, p.dx);
    switch (kind) {
      case Kind::on_path:
        m.x = p.x + 0.5 * sym();
        m.y = p.y + 0.5 * sym();
        m.psi = wrap_to_pi(course + 0.2 * sym());
        m.u = 1.0 + 0.2 * sym();
        m.v = 0.05 * sym();
        m.r = 0.05 * sym();
        break;
      case Kind::off_path:
        m.x = p.x + 1000.0 * sym();
        m.y = p.y + 1000.0 * sym();
        m.psi = 4.0 * kPi * sym();  // also unwrapped headings
        m.u = 3.0 * sym();
        m.v = 1.5 * sym();
        m.r = 1.0 * sym();
        break;
      case Kind::zero_speed:
        m.x = p.x + 50.0 * sym();
        m.y = p.y + 50.0 * sym();
        m.psi = kPi * sym();
        m.u = m.v = m.r = 0.0;
        break;
      case Kind::far:
        m.x = magnitude(4, 6);
        m.y = magnitude(4, 6);
        m.psi = magnitude(0, 6);
        m.u = magnitude(0, 3);
        m.v = magnitude(0, 3);
        m.r = magnitude(0, 3);
        break;
      case Kind::huge: {
        m = draw(Kind::on_path, t);
        double* f[] = {&m.x, &m.y, &m.psi, &m.u, &m.v, &m.r};
        const int n = 1 + static_cast<int>(unit01() * 3);
        for (int i = 0; i < n; ++i) *f[pick(6)] = magnitude(12, 300);
        if (unit01() < 0.2) m.t = magnitude(12, 300);
        break;
      }
      case Kind::tiny: {
        m = draw(Kind::on_path, t);
        double* f[] = {&m.x, &m.y, &m.psi, &m.u, &m.v, &m.r};
        for (double* x : f)
          if (unit01() < 0.5) *x = unit01() < 0.5 ? (sym() < 0 ? -kDenormal : kDenormal) : -0.0;
        break;
      }
      case Kind::nonfinite: {
        m = draw(unit01() < 0.5 ? Kind::on_path : Kind::off_path, t);
        double* f[] = {&m.t, &m.x, &m.y, &m.psi, &m.u, &m.v, &m.r};
        const double bad[] = {kNaN, kInf, -kInf, -kNaN};
        const int n = 1 + static_cast<int>(unit01() * 2.5);
        for (int i = 0; i < n; ++i) *f[pick(7)] = bad[pick(4)];
        break;
      }
      case Kind::kCount:
        break;
    }
    return m;
  }

  /// A kind drawn with weights that favour the plausible ones but keep hostile ones frequent.
  Kind kind() {
    static const double w[] = {0.30, 0.15, 0.10, 0.10, 0.15, 0.05, 0.15};
    double x = unit01();
    for (int i = 0; i < static_cast<int>(Kind::kCount); ++i) {
      if (x < w[i]) return static_cast<Kind>(i);
      x -= w[i];
    }
    return Kind::on_path;
  }

  double unit01() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }
  double sym() { return std::uniform_real_distribution<double>(-1.0, 1.0)(rng_); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  /// +-10^e with e uniform in [lo, hi].
  double magnitude(double lo, double hi) {
    const double e = lo + (hi - lo) * unit01();
    return (sym() < 0 ? -1.0 : 1.0) * std::pow(10.0, e);
  }

 private:
  Path path_;
  std::mt19937_64 rng_;
};

void expect_within(const Wrench& w, const ActuatorLimits& l) {
  const Wrench s = saturate(w, l);
  ASSERT_TRUE(std::isfinite(s.tau_u) && std::isfinite(s.tau_r));
  ASSERT_GE(s.tau_u, l.tau_u_min);
  ASSERT_LE(s.tau_u, l.tau_u_max);
  ASSERT_GE(s.tau_r, l.tau_r_min);
  ASSERT_LE(s.tau_r, l.tau_r_max);
}

/// The documented safe command, computed independently of Controller::safe_command().
Wrench expected_safe(const ActuatorLimits& l) {
  return {std::clamp(0.0, l.tau_u_min, l.tau_u_max), std::clamp(0.0, l.tau_r_min, l.tau_r_max)};
}

void expect_observable_state_finite(const Controller& c) {
  const GuidanceOutput& g = c.guidance();
  ASSERT_TRUE(std::isfinite(g.theta) && std::isfinite(g.x_e) && std::isfinite(g.y_e) &&
              std::isfinite(g.psi_d))
      << "guidance theta " << g.theta << " x_e " << g.x_e << " y_e " << g.y_e << " psi_d "
      << g.psi_d;
  ASSERT_GT(g.psi_d, -kPi);
  ASSERT_LE(g.psi_d, kPi);
  const auto names = c.signal_names();
  const auto values = c.signal_values();
  for (std::size_t i = 0; i < values.size(); ++i) {
    ASSERT_TRUE(std::isfinite(values[i])) << "signal " << names[i] << " = " << values[i];
  }
}

struct Tally {
  long steps = 0, faults = 0, nonfinite = 0, hostile_faults = 0, plausible_checked = 0;
};

int failures_so_far() {
  const ::testing::TestResult* r =
      ::testing::UnitTest::GetInstance()->current_test_info()->result();
  int n = 0;
  for (int i = 0; i < r->total_part_count(); ++i) n += r->GetTestPartResult(i).failed();
  return n;
}

/// Feeds `n` measurements of random kinds to `c`, checking the contract at every step. With
/// `hostile_finite` false, only plausible and non-finite kinds are drawn.
Tally hammer(Controller& c, Generator& gen, int n, const ActuatorLimits& limits,
             bool hostile_finite = true) {
  Tally tally;
  const Wrench safe = expected_safe(limits);
  const int failures_before = failures_so_far();
  c.reset(gen.draw(Kind::on_path, 0.0));
  // An absurd but finite measurement that the controller accepted (no fault) legitimately moves
  // its states far away (a path variable 1e200 m ahead, a huge adaptive estimate), after which
  // even a plausible measurement may overflow the law: the guard then returns the safe command.
  // "Plausible measurements never fault" is checked only while the history is plausible.
  bool tainted = false;
  for (int k = 1; k <= n; ++k) {
    Kind kind = gen.kind();
    if (!hostile_finite && !plausible(kind)) kind = Kind::nonfinite;
    const Measurement m = gen.draw(kind, k * c.context().control_period);
    const Wrench w = c.update(m);
    SCOPED_TRACE("step " + std::to_string(k) + " kind " + std::to_string(static_cast<int>(kind)));
    EXPECT_TRUE(std::isfinite(w.tau_u) && std::isfinite(w.tau_r))
        << "command (" << w.tau_u << ", " << w.tau_r << ") for measurement t " << m.t << " x "
        << m.x << " y " << m.y << " psi " << m.psi << " u " << m.u << " v " << m.v << " r " << m.r;
    expect_within(w, limits);
    expect_observable_state_finite(c);
    if (!finite(m)) {
      ++tally.nonfinite;
      EXPECT_TRUE(c.fault());
      EXPECT_EQ(w.tau_u, safe.tau_u);
      EXPECT_EQ(w.tau_r, safe.tau_r);
    } else if (c.fault()) {
      EXPECT_EQ(w.tau_u, safe.tau_u);  // the overflow guard gives the safe command too
      EXPECT_EQ(w.tau_r, safe.tau_r);
      if (!plausible(kind)) ++tally.hostile_faults;
    }
    if (plausible(kind) && !tainted) {
      EXPECT_FALSE(c.fault()) << "fault raised for a plausible measurement";
      ++tally.plausible_checked;
    }
    if (!plausible(kind) && finite(m) && !c.fault()) tainted = true;
    tally.faults += c.fault();
    ++tally.steps;
    if (failures_so_far() > failures_before) break;
  }
  return tally;
}

}  // namespace

// Thousands of random measurements of every kind, mixed, for each controller on two scenarios.
TEST(PropertyControllers, EveryCommandFiniteAndInsideTheLimits) {
  for (const char* name : kScenarios) {
    const Scenario s = load_scenario(name);
    for (const char* type : kTypes) {
      SCOPED_TRACE(std::string(name) + " / " + type);
      auto c = make_controller(s, type);
      Generator gen(s.path, 20240601u + std::string(type).size());
      const Tally t = hammer(*c, gen, 6000, s.truth.limits);
      EXPECT_EQ(t.steps, 6000);
      EXPECT_GT(t.nonfinite, 500);  // the non-finite path was exercised
      EXPECT_GE(t.faults, t.nonfinite);
      RecordProperty(std::string(type) + "_overflow_faults", std::to_string(t.hostile_faults));
      // Plausible and non-finite measurements only: a plausible one never faults.
      auto d = make_controller(s, type);
      Generator gen2(s.path, 99);
      const Tally t2 = hammer(*d, gen2, 4000, s.truth.limits, false);
      EXPECT_EQ(t2.steps, 4000);
      EXPECT_GT(t2.plausible_checked, 2000);
      EXPECT_GT(t2.nonfinite, 500);
    }
  }
}

// The safe command is zero clamped into the limits, also for limits that exclude zero, and for a
// controller whose very first measurement (reset) is non-finite.
TEST(PropertyControllers, SafeCommandIsZeroClampedIntoTheLimits) {
  const std::vector<std::vector<std::string>> limit_sets = {
      {},  // the scenario's symmetric limits: (0, 0)
      {"vessel.limits.tau_u_min=10", "vessel.limits.tau_u_max=300"},   // thrust only forward
      {"vessel.limits.tau_u_min=-300", "vessel.limits.tau_u_max=-5"},  // and only astern
      {"vessel.limits.tau_r_min=2", "vessel.limits.tau_r_max=50"},
      {"vessel.limits.tau_r_min=-50", "vessel.limits.tau_r_max=-0.5"},
  };
  for (const auto& sets : limit_sets) {
    const Scenario s = load_scenario("paper/straight-weak", sets);
    const Wrench safe = expected_safe(s.truth.limits);
    for (const char* type : kTypes) {
      SCOPED_TRACE(std::string(type) + (sets.empty() ? "" : " " + sets.front()));
      for (const Measurement bad :
           {Measurement{0, kNaN, 0, 0, 1, 0, 0}, Measurement{0, 0, 0, 0, 1, kInf, 0},
            Measurement{0, 0, 0, -kInf, 1, 0, 0}, Measurement{kNaN, 0, 5, 0, 1, 0, 0}}) {
        // A non-finite measurement after a good start...
        auto c = make_controller(s, type);
        c->reset(Measurement{0, 0, 5, 0, 1, 0, 0});
        c->update(Measurement{0.01, 0.01, 5, 0, 1, 0, 0});
        EXPECT_FALSE(c->fault());
        Wrench w = c->update(bad);
        EXPECT_TRUE(c->fault());
        EXPECT_EQ(w.tau_u, safe.tau_u);
        EXPECT_EQ(w.tau_r, safe.tau_r);
        // ...clears with the next finite one.
        w = c->update(Measurement{0.03, 0.03, 5, 0, 1, 0, 0});
        EXPECT_FALSE(c->fault());
        EXPECT_TRUE(std::isfinite(w.tau_u) && std::isfinite(w.tau_r));

        // A non-finite first measurement: reset must not poison the states.
        auto d = make_controller(s, type);
        d->reset(bad);
        w = d->update(bad);
        EXPECT_TRUE(d->fault());
        EXPECT_EQ(w.tau_u, safe.tau_u);
        EXPECT_EQ(w.tau_r, safe.tau_r);
        w = d->update(Measurement{0.02, 0, 5, 0, 1, 0, 0});
        EXPECT_FALSE(d->fault());
        EXPECT_TRUE(std::isfinite(w.tau_u) && std::isfinite(w.tau_r));
        expect_observable_state_finite(*d);
      }
    }
  }
}

// A non-finite measurement leaves no trace: a controller that sees bursts of NaN/inf among good
// measurements commands, at every good one, exactly (bit for bit) what a twin that never saw the
// bad ones commands.
TEST(PropertyControllers, NonFiniteMeasurementsLeaveNoTrace) {
  for (const char* name : kScenarios) {
    const Scenario s = load_scenario(name);
    for (const char* type : kTypes) {
      SCOPED_TRACE(std::string(name) + " / " + type);
      auto a = make_controller(s, type);
      auto b = make_controller(s, type);
      Generator gen(s.path, 77);
      const Measurement m0 = gen.draw(Kind::on_path, 0.0);
      a->reset(m0);
      b->reset(m0);
      long compared = 0;
      for (int k = 1; k <= 3000; ++k) {
        const double t = 0.01 * k;
        // Bursts of 1-20 non-finite measurements, separated by runs of good ones.
        const bool bad = (k / 25) % 3 == 1 && gen.unit01() < 0.8;
        const Measurement m =
            bad ? gen.draw(Kind::nonfinite, t)
                : gen.draw(gen.unit01() < 0.7 ? Kind::on_path : Kind::off_path, t);
        const Wrench wa = a->update(m);
        if (!finite(m)) {
          ASSERT_TRUE(a->fault());
          continue;
        }
        const Wrench wb = b->update(m);
        ASSERT_EQ(wa.tau_u, wb.tau_u) << "step " << k;
        ASSERT_EQ(wa.tau_r, wb.tau_r) << "step " << k;
        ASSERT_EQ(a->fault(), b->fault());
        ASSERT_EQ(a->guidance().theta, b->guidance().theta);
        ++compared;
      }
      EXPECT_GT(compared, 1500);
    }
  }
}

// Long sequences of one hostile kind (a sensor stuck at NaN, at +inf, at 1e300, at zero speed):
// the controller keeps returning finite commands and recovers when good data returns.
TEST(PropertyControllers, StuckSensorsAndRecovery) {
  const Scenario s = load_scenario("paper/curve-weak");
  const Wrench safe = expected_safe(s.truth.limits);
  for (const char* type : kTypes) {
    for (const double stuck : {kNaN, kInf, -kInf, 1e300, -1e300, 1e12, 0.0}) {
      SCOPED_TRACE(std::string(type) + " stuck at " + std::to_string(stuck));
      auto c = make_controller(s, type);
      Generator gen(s.path, 5);
      c->reset(gen.draw(Kind::on_path, 0.0));
      for (int field = 0; field < 6; ++field) {
        for (int k = 0; k < 200; ++k) {
          Measurement m = gen.draw(Kind::on_path, 0.01 * k);
          double* f[] = {&m.x, &m.y, &m.psi, &m.u, &m.v, &m.r};
          *f[field] = stuck;
          const Wrench w = c->update(m);
          ASSERT_TRUE(std::isfinite(w.tau_u) && std::isfinite(w.tau_r));
          expect_within(w, s.truth.limits);
          expect_observable_state_finite(*c);
          if (!std::isfinite(stuck)) {
            ASSERT_TRUE(c->fault());
            ASSERT_EQ(w.tau_u, safe.tau_u);
            ASSERT_EQ(w.tau_r, safe.tau_r);
          }
          if (stuck == 0.0) {
            ASSERT_FALSE(c->fault());
          }
        }
        // Good data again: within a few periods no fault and finite commands.
        bool recovered = false;
        for (int k = 0; k < 5 && !recovered; ++k) {
          const Wrench w = c->update(gen.draw(Kind::on_path, 0.01 * k));
          ASSERT_TRUE(std::isfinite(w.tau_u) && std::isfinite(w.tau_r));
          recovered = !c->fault();
        }
        EXPECT_TRUE(recovered) << "field " << field;
      }
    }
  }
}

// Extreme gains: a short closed-loop run ends ok, faulted or diverged, never with a non-finite
// value in the record and never outside the limits; or the controller refuses the gains when it is
// built (make_controller's ScenarioError: an unstable discretisation), which the CLI reports as
// invalid input.
TEST(PropertyControllers, ExtremeGainsGiveFiniteRecordsOrDivergedStatus) {
  const std::vector<std::vector<std::string>> cases = {
      {"controller.aftc.k_r=1e9"},
      {"controller.aftc.c_r=1e6"},
      {"controller.aftc.c_u=1e6", "controller.aftc.c_r=1e6"},
      {"controller.aftc.k_u=1e9"},
      {"controller.aftc.k_psi=1e6"},
      {"controller.aftc.k_beta=1e6"},
      {"controller.aftc.k_s=1e9"},
      {"controller.aftc.Delta=1e-9"},
      {"controller.aftc.Delta=1e9"},
      {"controller.aftc.k_zeta_r=1e6", "controller.aftc.k_zeta_u=1e6"},
      {"controller.aftc.D2_r=1e6", "controller.aftc.D2_u=1e6"},
      {"controller.aftc.k_r=1e-12", "controller.aftc.k_psi=1e-12", "controller.aftc.k_u=1e-12"},
      {"controller.type=annc", "controller.annc.k_r=1e9"},
      {"controller.type=annc", "controller.annc.k_u=1e9"},
      {"controller.type=annc", "controller.annc.gamma_r=1e9", "controller.annc.gamma_u=1e9"},
      {"controller.type=annc", "controller.annc.k_psi=1e6"},
      {"controller.type=annc", "controller.annc.k_s=1e9"},
      {"controller.type=annc", "controller.annc.lookahead=1e-9"},
      {"controller.type=los-pid", "controller.los_pid.omega_psi=1e6"},
      {"controller.type=los-pid", "controller.los_pid.omega_u=1e6"},
      {"controller.type=los-pid", "controller.los_pid.guidance.k_s=1e9"},
      {"controller.type=los-pid", "controller.los_pid.guidance.Delta=1e-9"},
      {"controller.type=los-pid", "controller.los_pid.integral_psi=1e9"},
  };
  int ok = 0, faulted = 0, diverged = 0, refused = 0;
  for (auto sets : cases) {
    SCOPED_TRACE(sets.back());
    sets.push_back("duration=20");
    sets.push_back("output.record_every=1");
    const Scenario s = load_scenario("paper/straight-weak", sets);
    RunArtifacts run;
    try {
      run = run_scenario(s);
    } catch (const ScenarioError& e) {
      ++refused;
      ASSERT_EQ(e.issues().size(), 1u);
      EXPECT_EQ(e.issues()[0].key_path.rfind("controller.", 0), 0u) << e.what();
      EXPECT_NE(e.issues()[0].message.find("control"), std::string::npos) << e.what();
      continue;
    }
    const RunResult& r = run.result;
    if (r.status == RunStatus::ok) {
      ++ok;
    } else if (r.status == RunStatus::faulted) {  // the safe command: still finite and limited
      ++faulted;
      EXPECT_GT(r.fault_periods, 0);
    } else {
      ++diverged;
      EXPECT_FALSE(r.reason.empty());
    }
    const Recorder& rec = *run.recorder;
    ASSERT_GT(rec.rows(), 0u);
    // No NaN anywhere; every value finite except the Lyapunov monitor's V (AFTC), a sum of
    // squares that may overflow to +inf when an unstable discretisation drives an estimate to
    // ~1e300 (summary.json then says lyapunov.finite = false).
    const auto data = rec.data();
    const std::size_t lyap = rec.column_index("lyapunov_V");
    for (std::size_t i = 0; i < data.size(); ++i) {
      const std::size_t col = i % rec.columns();
      ASSERT_FALSE(std::isnan(data[i]))
          << "row " << i / rec.columns() << " column " << rec.column_names()[col];
      if (col == lyap) {
        ASSERT_GE(data[i], 0.0);
      } else {
        ASSERT_TRUE(std::isfinite(data[i]))
            << "row " << i / rec.columns() << " column " << rec.column_names()[col];
      }
    }
    if (r.monitor && !r.monitor->finite) RecordProperty("lyapunov_overflow_" + sets.front(), 1);
    const std::size_t tu = rec.column_index("tau_u"), tr = rec.column_index("tau_r");
    const ActuatorLimits& l = s.truth.limits;
    for (std::size_t k = 0; k < rec.rows(); ++k) {
      const double u = data[k * rec.columns() + tu], rr = data[k * rec.columns() + tr];
      ASSERT_TRUE(u >= l.tau_u_min && u <= l.tau_u_max && rr >= l.tau_r_min && rr <= l.tau_r_max);
    }
    for (const auto& [metric, value] : metric_list(r.metrics))
      // (settling times may be "never"; the estimation metrics are null without a filter, the
      // mission's without a waypoint path, the tail's mean speeds when the run ended before it)
      if (metric.rfind("settling", 0) != 0 && metric.rfind("est_", 0) != 0 &&
          metric.rfind("mission_", 0) != 0 && metric.rfind("waypoints_", 0) != 0 &&
          metric.rfind("mean_u", 0) != 0) {
        EXPECT_TRUE(std::isfinite(value)) << metric;
      }
  }
  RecordProperty("ok", ok);
  RecordProperty("faulted", faulted);
  RecordProperty("diverged", diverged);
  RecordProperty("refused", refused);
  EXPECT_GT(ok + faulted + diverged, static_cast<int>(cases.size()) / 2);
}

// Degenerate geometry that scenarios cannot express (they reject radius <= 0, wavelength <= 0,
// repeated waypoints) but the API can: a circle of radius 0 (theta / 0: p, p' and p'' not
// finite), of vanishing radius (p'' ~ 1e300 or infinite), a sine whose p'_x vanishes, a sine whose
// p' overflows. None of the path types can give a zero tangent with a finite p (|p'| = 1 for lines,
// circles and polylines, |p'| >= 1 for the sine), so path_frame's kMinPathSpeed guard is a
// backstop; what reaches the controllers here is non-finite geometry. Commands stay finite and
// inside the limits.
TEST(PropertyControllers, DegeneratePathsGiveFiniteCommands) {
  const Scenario base = load_scenario("paper/straight-weak");
  const std::vector<Path> paths = {CirclePath{0.0, 0.0, 0.0, 0.0, true},
                                   CirclePath{0.0, 0.0, 1e-300, 0.0, true},
                                   CirclePath{0.0, 0.0, 1e-12, 0.0, false},
                                   SineCurve{-20.0, 20.0, 0.0, 0.0},  // p'_x = 0 at theta = 0
                                   SineCurve{1e300, 1e-300, 0.0, 0.0}};
  for (std::size_t i = 0; i < paths.size(); ++i) {
    for (const char* type : kTypes) {
      SCOPED_TRACE(std::string(type) + " path " + std::to_string(i));
      Scenario s = base;
      s.path = paths[i];
      auto c = make_controller(s, type);
      Generator gen(StraightLine{}, 9);
      c->reset(gen.draw(Kind::on_path, 0.0));
      for (int k = 1; k <= 2000; ++k) {
        const Kind kind = k % 10 == 0 ? Kind::nonfinite : (k % 3 ? Kind::on_path : Kind::off_path);
        const Wrench w = c->update(gen.draw(kind, 0.01 * k));
        ASSERT_TRUE(std::isfinite(w.tau_u) && std::isfinite(w.tau_r)) << "step " << k;
        expect_within(w, s.truth.limits);
      }
    }
  }
  // The frame where p'_x vanishes: finite.
  for (const double theta : {0.0, 1.0, -5.0, 1e6}) {
    const PathFrame f = path_frame(SineCurve{-20.0, 20.0, 0.0, 0.0}, theta, 3.0, -4.0);
    EXPECT_TRUE(std::isfinite(f.gamma_p) && std::isfinite(f.x_e) && std::isfinite(f.y_e) &&
                std::isfinite(f.dgamma_dtheta) && f.path_speed > 0.0);
    const double rate = path_variable_rate(f, 1.0, 0.3, 10.0);
    EXPECT_TRUE(std::isfinite(rate));
  }
}

// The closed loop on a degenerate path: ok or diverged, a finite record.
TEST(PropertyControllers, ClosedLoopOnDegeneratePathHasFiniteRecord) {
  for (const char* type : kTypes) {
    SCOPED_TRACE(type);
    Scenario s = load_scenario("paper/straight-weak", {"duration=10", "output.record_every=1"});
    s.path = CirclePath{0.0, 0.0, 1e-12, 0.0, true};
    const RunArtifacts run = run_scenario(s, type);
    const auto data = run.recorder->data();
    for (std::size_t i = 0; i < data.size(); ++i) {
      ASSERT_TRUE(std::isfinite(data[i]))
          << run.recorder->column_names()[i % run.recorder->columns()];
    }
  }
}

// The same through the CLI: timeseries.csv never holds "nan" (nor "inf", but in lyapunov_V), the
// exit code is 0 (ok), 3 (diverged), 5 (faulted) or 2 (gains refused), never a crash.
TEST(PropertyControllers, ExtremeGainsThroughTheCliNeverWriteNaN) {
  const auto work = test::scratch_dir("extreme_cli");
  const char* const cases[] = {"--set controller.aftc.k_r=1e9",
                               "--set controller.aftc.c_r=1e6 --set controller.aftc.c_u=1e6",
                               "--set controller.aftc.k_beta=1e6",
                               "--set controller.aftc.k_s=1e9",
                               "--controller annc --set controller.annc.k_r=1e9",
                               "--controller los-pid --set controller.los_pid.guidance.k_s=1e9",
                               "--controller los-pid --set controller.los_pid.omega_psi=1e6"};
  int i = 0;
  for (const char* extra : cases) {
    SCOPED_TRACE(extra);
    const auto out = work / ("out" + std::to_string(i++));
    const test::CliResult r = test::run_cli(
        "run paper/straight-weak --set duration=20 --set output.record_every=1 "
        "--set output.lyapunov=true " +
            std::string(extra) + " --out '" + out.string() + "'",
        work);
    ASSERT_TRUE(r.code == 0 || r.code == 2 || r.code == 3 || r.code == 5) << r.code << " " << r.err;
    if (r.code == 2) continue;
    const std::string csv = test::slurp((out / "timeseries.csv").string());
    ASSERT_FALSE(csv.empty());
    EXPECT_EQ(csv.find("nan"), std::string::npos);
    const std::size_t header_end = csv.find('\n');
    const bool has_lyapunov = csv.substr(0, header_end).ends_with(",lyapunov_V");
    std::size_t at = csv.find("inf");
    while (at != std::string::npos) {
      const std::size_t line_end = csv.find('\n', at);
      // Only as the last field (lyapunov_V) of its line.
      EXPECT_TRUE(has_lyapunov && line_end == at + 3) << "inf in a column other than lyapunov_V";
      at = csv.find("inf", at + 3);
    }
    EXPECT_EQ(r.code == 3, test::slurp((out / "summary.json").string()).find("\"diverged\"") !=
                               std::string::npos);
  }
}
