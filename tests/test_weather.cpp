// Wind, waves, the weather presets and the WAM-V (docs/model.md, "Wind", "Waves",
// "Weather"; docs/vessels.md, "WAM-V").
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "coxswain/core/math.hpp"
#include "coxswain/environment/weather.hpp"
#include "coxswain/experiment/run.hpp"
#include "coxswain/scenario/scenario.hpp"
#include "coxswain/sim/closed_loop.hpp"
#include "coxswain/vessel/vessel_presets.hpp"

using namespace coxswain;

namespace {

constexpr double kDeg = kPi / 180.0;

/// The final state of an open-loop run of the built-in defaults with `sets`.
VesselState final_state(const std::vector<std::string>& sets) {
  std::vector<std::string> all = {"controller.type=open-loop"};
  all.insert(all.end(), sets.begin(), sets.end());
  const Scenario s = default_scenario(all);
  auto c = make_controller(s);
  const RunResult r = simulate(s.loop, s.truth, s.initial, *c, nullptr);
  EXPECT_EQ(r.status, RunStatus::ok);
  return r.final_state;
}

/// The positive root of a x^2 + b x + c = 0 (a >= 0).
double root(double a, double b, double c) {
  if (a == 0.0) return -c / b;
  return (-b + std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
}

// ------------------------------------------------------------------------------------ wind

TEST(WindCoefficients, BlendermannReproducesHisTableAtZeroNinetyAndOneEightyDegrees) {
  // Blendermann (1994), the table of Fossen (2021, sec. 10.1.2) (MSS blendermann94.m): at a head
  // wind C_X = -CD_l,AF(0), at a stern wind C_X = CD_l,AF(pi), abeam C_Y = CD_t and
  // C_N = (s_L / L) CD_t, for every ship type.
  ASSERT_EQ(blendermann_ships().size(), 17u);
  for (const auto& ship : blendermann_ships()) {
    WindCoefficients c;
    c.model = "blendermann";
    c.ship_type = std::string(ship.name);
    c.frontal_area = 160.7;  // MSS exWindForce.m's research vessel
    c.lateral_area = 434.8;
    c.lateral_centroid = 1.48;
    const WindLoad w = make_wind_load(c, 55.0);
    const auto head = wind_coefficients_at(w, 0.0);
    const auto stern = wind_coefficients_at(w, kPi);
    const auto beam = wind_coefficients_at(w, 0.5 * kPi);
    EXPECT_NEAR(head.cx, -ship.cd_l_bow, 1e-12) << ship.name;
    EXPECT_NEAR(stern.cx, ship.cd_l_stern, 1e-12) << ship.name;
    EXPECT_NEAR(head.cy, 0.0, 1e-12) << ship.name;
    EXPECT_NEAR(beam.cy, ship.cd_t, 1e-12) << ship.name;
    EXPECT_NEAR(beam.cx, 0.0, 1e-12) << ship.name;
    EXPECT_NEAR(beam.cn, 1.48 / 55.0 * ship.cd_t, 1e-12) << ship.name;
    // The other side mirrors: C_X even in gamma, C_Y and C_N odd.
    const auto port = wind_coefficients_at(w, 50.0 * kDeg);
    const auto starboard = wind_coefficients_at(w, -50.0 * kDeg);
    EXPECT_NEAR(port.cx, starboard.cx, 1e-12);
    EXPECT_NEAR(port.cy, -starboard.cy, 1e-12);
    EXPECT_NEAR(port.cn, -starboard.cn, 1e-12);
  }
  // The drilling vessel's ranges (0.70-1.00, 0.75-1.10) enter as their midpoints, as MSS does.
  EXPECT_DOUBLE_EQ(find_blendermann_ship("drilling-vessel")->cd_l_bow, 0.85);
  EXPECT_DOUBLE_EQ(find_blendermann_ship("drilling-vessel")->cd_l_stern, 0.925);
}

TEST(WindCoefficients, BlendermannAtThirtyAndSixtyDegreesIsHisFormula) {
  // The research vessel of MSS exWindForce.m: his eqs. at 30 and 60 degrees, written out here.
  WindCoefficients c;
  c.model = "blendermann";
  c.ship_type = "research-vessel";
  c.frontal_area = 160.7;
  c.lateral_area = 434.8;
  c.lateral_centroid = 1.48;
  const WindLoad w = make_wind_load(c, 55.0);
  for (double deg : {30.0, 60.0, 120.0, 150.0}) {
    const double g = deg * kDeg;
    const double cdl_af = deg < 90.0 ? 0.55 : 0.65, cdt = 0.85, delta = 0.60;
    const double cdl = cdl_af * 160.7 / 434.8;
    const double den = 1.0 - 0.5 * delta * (1.0 - cdl / cdt) * std::pow(std::sin(2.0 * g), 2);
    const double cx = -cdl_af * std::cos(g) / den, cy = cdt * std::sin(g) / den;
    const double cn = (1.48 / 55.0 - 0.18 * (g - 0.5 * kPi)) * cy;
    const auto v = wind_coefficients_at(w, g);
    EXPECT_NEAR(v.cx, cx, 1e-12) << deg;
    EXPECT_NEAR(v.cy, cy, 1e-12) << deg;
    EXPECT_NEAR(v.cn, cn, 1e-12) << deg;
  }
}

TEST(WindCoefficients, AreasModelAndTheWamvsAreVrxsCoefficients) {
  WindCoefficients c;
  c.model = "areas";
  c.frontal_area = 2.0;
  c.lateral_area = 5.0;
  c.cx = 0.7;
  c.cy = 0.9;
  c.cn = 0.1;
  const WindLoad w = make_wind_load(c, 4.0);
  EXPECT_NEAR(wind_coefficients_at(w, 0.0).cx, -0.7, 1e-15);
  EXPECT_NEAR(wind_coefficients_at(w, kPi).cx, 0.7, 1e-15);
  EXPECT_NEAR(wind_coefficients_at(w, 0.5 * kPi).cy, 0.9, 1e-15);
  EXPECT_NEAR(wind_coefficients_at(w, 0.25 * kPi).cn, 0.1, 1e-15);
  // The WAM-V: VRX's wind force (0.5 u|u|, 0.5 v|v|, -2 (0.33) u v) on the air's body velocity
  // (u, v) in a head wind and abeam, and its moment at 45 degrees.
  const auto p = find_vessel_preset("wam-v");
  ASSERT_TRUE(p);
  const WindLoad wv = make_wind_load(p->wind, p->length);
  const double V = 6.0;
  EXPECT_NEAR(wind_load(wv, V, 0.0).u, -0.5 * V * V, 1e-12);  // air from ahead: pushed astern
  EXPECT_NEAR(wind_load(wv, 0.0, V).v, -0.5 * V * V, 1e-12);
  const double a = V / std::sqrt(2.0);
  EXPECT_NEAR(wind_load(wv, a, -a).r, -2.0 * 0.33 * (-a) * a, 1e-12);
}

TEST(WindLoad, ANorthWindPushesSouth) {
  // Meteorology's direction: a wind FROM the north (0 degrees) blows towards the south.
  const AirVelocity air = air_velocity(10.0, 0.0);
  EXPECT_NEAR(air.north, -10.0, 1e-12);
  EXPECT_NEAR(air.east, 0.0, 1e-12);
  const auto p = find_vessel_preset("wam-v");
  const WindLoad w = make_wind_load(p->wind, p->length);
  const BodyForce f = wind_load_on(w, air, 0.0, 0.0, 1.0, 0.0);  // heading north, at rest
  EXPECT_LT(f.u, 0.0);
  EXPECT_NEAR(f.v, 0.0, 1e-12);
}

TEST(WindDrift, ConstantWindOnAVesselAtRestDriftsAtTheSpeedTheLoadsPredict) {
  // paper-usv given wind areas: a wind from ahead (north) and one from the beam (east), no
  // gusts, the vessel at rest with no thrust. Steady state: d11 u = -k_x |u - u_w| (u - u_w),
  // u_w = -V (analytic: a quadratic), the heading held (a head wind has no moment).
  const double V = 8.0, kx = 0.5 * kAirDensity * 0.8 * 2.0, ky = 0.5 * kAirDensity * 0.9 * 5.0;
  const std::vector<std::string> data = {"vessel.length=4",
                                         "vessel.wind.model=areas",
                                         "vessel.wind.frontal_area=2",
                                         "vessel.wind.lateral_area=5",
                                         "vessel.wind.cx=0.8",
                                         "vessel.wind.cy=0.9",
                                         "vessel.wind.cn=0.1",
                                         "duration=300",
                                         "environment.wind.speed=8"};
  std::vector<std::string> head = data;
  head.push_back("environment.wind.direction_deg=0");
  const VesselState a = final_state(head);
  // w = u + V > 0 solves kx w^2 + d11 (w - V) = 0
  const double w = root(kx, 70.0, -70.0 * V);
  EXPECT_NEAR(a.u, w - V, 1e-6);
  EXPECT_NEAR(a.v, 0.0, 1e-9);
  EXPECT_NEAR(a.psi, 0.0, 1e-9);
  std::vector<std::string> beam = data;
  beam.push_back("environment.wind.direction_deg=90");
  const VesselState b = final_state(beam);
  const double wv = root(ky, 100.0, -100.0 * V);
  EXPECT_NEAR(b.v, wv - V, 1e-6);
  EXPECT_NEAR(b.u, 0.0, 1e-9);
  // The WAM-V with its quadratic surge damping: d11 u + d11_u u^2 = k_x (u + V)^2 for u < 0,
  // solved by bisection.
  const VesselState c =
      final_state({"vessel.preset=wam-v", "duration=200", "environment.wind.speed=8",
                   "environment.wind.direction_deg=0"});
  double lo = -V, hi = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double u = 0.5 * (lo + hi);
    const double f = 51.3 * u - 72.4 * u * u + 0.5 * (u + V) * (u + V);  // damping + wind
    (f > 0.0 ? hi : lo) = u;
  }
  EXPECT_NEAR(c.u, 0.5 * (lo + hi), 1e-6);
}

TEST(WindGusts, StandardDeviationAndCorrelationAsStated) {
  // sigma = 1.5 m/s about 10 m/s, T = 5 s, h = 0.1 s: 4e5 periods (40,000 s, 8,000 T).
  WindSpec spec;
  spec.speed = 10.0;
  spec.gusts = {1.5, 5.0, 7};
  WindProcess p(spec, 0.1);
  const int n = 400000, lag = 50;  // T / h
  std::vector<double> g(n);
  for (int i = 0; i < n; ++i) {
    g[static_cast<std::size_t>(i)] = p.speed() - 10.0;
    p.advance();
  }
  double m = 0, v = 0, c = 0;
  for (double x : g) m += x;
  m /= n;
  for (int i = 0; i < n; ++i) {
    const double d = g[static_cast<std::size_t>(i)] - m;
    v += d * d;
    if (i + lag < n) c += d * (g[static_cast<std::size_t>(i + lag)] - m);
  }
  v /= n;
  c /= (n - lag);
  EXPECT_NEAR(std::sqrt(v), 1.5, 0.05);      // 3 %: the estimate's spread is about 1.1 %
  EXPECT_NEAR(c / v, std::exp(-1.0), 0.03);  // e^-1 at lag T
  EXPECT_NEAR(m, 0.0, 0.1);
  // Seeded: the same seed, the same speeds; another seed, others.
  WindProcess a(spec, 0.1), b(spec, 0.1);
  WindSpec other = spec;
  other.gusts.seed = 8;
  WindProcess o(other, 0.1);
  a.advance();
  b.advance();
  o.advance();
  EXPECT_EQ(a.speed(), b.speed());
  EXPECT_NE(a.speed(), o.speed());
}

// ------------------------------------------------------------------------------------ waves

/// In-place radix-2 FFT (the record's length a power of two).
void fft(std::vector<std::complex<double>>& x) {
  const std::size_t n = x.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double a = -2.0 * kPi / static_cast<double>(len);
    const std::complex<double> wl(std::cos(a), std::sin(a));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const auto u = x[i + k], v = x[i + k + len / 2] * w;
        x[i + k] = u + v;
        x[i + k + len / 2] = u - v;
        w *= wl;
      }
    }
  }
}

/// m0 and m1 of a spectrum by the trapezoidal rule from 0.2 w_p to 40 w_p.
void spectrum_moments(const WaveSpec& w, double& m0, double& m1) {
  const double wp = 2.0 * kPi / w.tp, a = 0.2 * wp, b = 40.0 * wp;
  const int n = 200000;
  const double d = (b - a) / n;
  m0 = m1 = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double om = a + i * d, f = (i == 0 || i == n) ? 0.5 : 1.0;
    m0 += f * d * wave_spectrum(w, om);
    m1 += f * d * om * wave_spectrum(w, om);
  }
}

TEST(Waves, LongRecordGivesBackHsAndPeakPeriodWithinTwoPercent) {
  // The elevation at a fixed point as the loop's phasors carry it (SeaAtVessel), 2^15 samples of
  // 0.25 s (2.3 hours); its periodogram's m0 and m1 give H_s = 4 sqrt(m0) and the mean period
  // T1 = 2 pi m0 / m1, and T_p = T1 times the spectrum's own T_p / T1.
  const auto t0 = std::chrono::steady_clock::now();
  struct Case {
    const char* spectrum;
    const char* spreading;
    double hs, tp;
  };
  for (const Case& k : {Case{"jonswap", "cosine", 0.5, 3.0}, Case{"jonswap", "none", 2.0, 7.0},
                        Case{"pierson-moskowitz", "cosine", 1.0, 6.0}}) {
    WaveSpec w;
    w.spectrum = k.spectrum;
    w.spreading = k.spreading;
    w.hs = k.hs;
    w.tp = k.tp;
    w.seed = 3;
    const Sea sea = make_sea(w);
    const double h = 0.25;
    SeaAtVessel at(sea, WaveHull{}, h, 0.0, 0.0);
    const std::size_t n = 1u << 15;
    std::vector<std::complex<double>> x(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = at.motion(1.0, 0.0).elevation;
      at.advance(static_cast<long>(i + 1), 0.0, 0.0);
    }
    double mean = 0.0;
    for (const auto& v : x) mean += v.real();
    mean /= static_cast<double>(n);
    for (auto& v : x) v -= mean;
    fft(x);
    // One-sided periodogram: S(w_j) dw = 2 |X_j|^2 / n^2, w_j = 2 pi j / (n h).
    double m0 = 0.0, m1 = 0.0;
    for (std::size_t j = 1; j < n / 2; ++j) {
      const double p = 2.0 * std::norm(x[j]) / (static_cast<double>(n) * n);
      m0 += p;
      m1 += p * 2.0 * kPi * static_cast<double>(j) / (static_cast<double>(n) * h);
    }
    double s0, s1;
    spectrum_moments(w, s0, s1);
    const double hs = 4.0 * std::sqrt(m0);
    const double tp = (2.0 * kPi * m0 / m1) * (w.tp / (2.0 * kPi * s0 / s1));
    std::printf("[ record   ] %s %s: H_s %.4f of %.4f, T_p %.4f of %.4f\n", k.spectrum, k.spreading,
                hs, w.hs, tp, w.tp);
    EXPECT_NEAR(hs / w.hs, 1.0, 0.02) << k.spectrum << " " << k.hs;
    EXPECT_NEAR(tp / w.tp, 1.0, 0.02) << k.spectrum << " " << k.tp;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ wall     ] long-record spectral test: %.3f s\n", secs);
}

TEST(Waves, SpectraPeakAtTheirPeakPeriodAndHoldHs) {
  for (const char* spectrum : {"jonswap", "pierson-moskowitz"}) {
    WaveSpec w;
    w.spectrum = spectrum;
    w.hs = 1.0;
    w.tp = 4.5;
    const double wp = 2.0 * kPi / w.tp;
    EXPECT_GT(wave_spectrum(w, wp), wave_spectrum(w, 0.98 * wp));
    EXPECT_GT(wave_spectrum(w, wp), wave_spectrum(w, 1.02 * wp));
    double m0, m1;
    spectrum_moments(w, m0, m1);
    // DNV's normalization A_gamma holds H_s within a few percent; the realization's m0 is
    // H_s^2 / 16 exactly.
    EXPECT_NEAR(4.0 * std::sqrt(m0), 1.0, 0.03) << spectrum;
    const Sea sea = make_sea(w);
    double v = 0.0;
    for (int i = 0; i < sea.count; ++i)
      v += 0.5 * sea.c[static_cast<std::size_t>(i)].amplitude *
           sea.c[static_cast<std::size_t>(i)].amplitude;
    EXPECT_NEAR(4.0 * std::sqrt(v), 1.0, 1e-12);
  }
}

TEST(Waves, BarrierReflectionIsUrsellsLimits) {
  // Ursell (1947): no reflection as k d -> 0 (there |R| ~ (pi / 2) (k d)^2), full reflection as
  // k d grows, |R|^2 + |T|^2 = 1 with |T| = K1 / sqrt(pi^2 I1^2 + K1^2).
  EXPECT_EQ(barrier_reflection(0.0), 0.0);
  EXPECT_NEAR(std::sqrt(barrier_reflection(1e-3)), 0.5 * kPi * 1e-6, 1e-9);
  EXPECT_NEAR(barrier_reflection(10.0), 1.0, 1e-9);
  EXPECT_EQ(barrier_reflection(100.0), 1.0);
  double last = 0.0;
  for (double x = 0.05; x < 5.0; x += 0.05) {
    EXPECT_GT(barrier_reflection(x), last);
    last = barrier_reflection(x);
  }
}

TEST(Waves, PeakPeriodOutsideTheSpectrumsRangeIsRefused) {
  WaveSpec w;
  w.hs = 1.0;
  w.tp = 3.0;  // T_p / sqrt(H_s) = 3 < 3.6
  EXPECT_THROW(make_sea(w), std::invalid_argument);
  w.tp = 6.0;  // > 5: JONSWAP's range ends, PM's does not
  EXPECT_THROW(make_sea(w), std::invalid_argument);
  w.spectrum = "pierson-moskowitz";
  EXPECT_NO_THROW(make_sea(w));
  w.spectrum = "bretschneider";
  EXPECT_THROW(make_sea(w), std::invalid_argument);
}

TEST(Waves, PhasorsFollowTheExactSeaAlongAMovingTrack) {
  WaveSpec w;
  w.hs = 0.8;
  w.tp = 4.0;
  const Sea sea = make_sea(w);
  const double h = 0.01;
  SeaAtVessel at(sea, WaveHull{}, h, 0.0, 0.0);
  double worst = 0.0;
  for (long k = 1; k <= 5000; ++k) {
    const double t = k * h, x = 1.5 * t, y = 0.3 * t + 0.01 * std::sin(t);
    at.advance(k, x, y);
    worst = std::max(worst, std::abs(at.motion(1.0, 0.0).elevation - sea.elevation(t, x, y)));
  }
  EXPECT_LT(worst, 1e-11);
}

TEST(Waves, MeanDriftIsNewmansSumAndFirstOrderMotionTheOrbitalDisplacement) {
  // A long-crested sea from the north on a hull heading north: the mean of Newman's drift over a
  // long record is sum a_i^2 T_i (T_i = rho g / 2 |R(k_i d)|^2 B_wl, Ursell's barrier), pushing
  // south (astern); no sway drift; Var(x_wf) = m0, y_wf = 0, no yaw (head seas).
  WaveSpec w;
  w.hs = 0.5;
  w.tp = 3.2;
  w.spreading = "none";
  const Sea sea = make_sea(w);
  const WaveHull hull{4.9, 0.66, 0.078};
  const double h = 0.1;
  SeaAtVessel at(sea, hull, h, 0.0, 0.0);
  double expected = 0.0;
  for (int i = 0; i < sea.count; ++i) {
    const auto& c = sea.c[static_cast<std::size_t>(i)];
    const double x = c.k * hull.draft;
    const double pi1 = kPi * std::cyl_bessel_i(1.0, x), k1 = std::cyl_bessel_k(1.0, x);
    expected += c.amplitude * c.amplitude * 0.5 * kSeaWaterDensity * kWaveGravity *
                (pi1 * pi1 / (pi1 * pi1 + k1 * k1)) * hull.waterline_beam;
  }
  const int n = 200000;
  double fx = 0.0, fy = 0.0, xx = 0.0, yy = 0.0, pp = 0.0;
  for (int k = 0; k < n; ++k) {
    const BodyForce f = at.drift(1.0, 0.0);
    const WaveMotion m = at.motion(1.0, 0.0);
    fx += f.u;
    fy += f.v;
    xx += m.x * m.x;
    yy += m.y * m.y;
    pp += m.psi * m.psi;
    at.advance(k + 1, 0.0, 0.0);
  }
  EXPECT_NEAR(fx / n, -expected, 0.01 * expected);
  EXPECT_NEAR(fy / n, 0.0, 1e-9);
  EXPECT_NEAR(xx / n, w.hs * w.hs / 16.0, 0.01 * w.hs * w.hs / 16.0);
  EXPECT_LT(yy / n, 1e-20);
  EXPECT_LT(pp / n, 1e-20);
  // Heading 45 degrees: the hull turns with the material line along its axis, psi_wf =
  // -sum (a k / 2) sin(2 beta) cos(phi) with beta = 135 degrees: Var = sum (a k / 2)^2 / 2.
  SeaAtVessel at45(sea, hull, h, 0.0, 0.0);
  const double c45 = std::cos(kPi / 4), s45 = std::sin(kPi / 4);
  double var = 0.0, p45 = 0.0;
  for (int i = 0; i < sea.count; ++i) {
    const auto& c = sea.c[static_cast<std::size_t>(i)];
    var += 0.5 * std::pow(0.5 * c.amplitude * c.k, 2);
  }
  for (int k = 0; k < n; ++k) {
    p45 += std::pow(at45.motion(c45, s45).psi, 2);
    at45.advance(k + 1, 0.0, 0.0);
  }
  EXPECT_NEAR(p45 / n, var, 0.02 * var);
}

TEST(MeanWeatherLoadBound, IsTheWindsLargestLoadPerAxisAndTheHeadAndBeamSeasMeanDrift) {
  // The WAM-V's areas model (X = -kx V u, Y = -ky V v, N = -kn u v relative to the air): at
  // rest in a 3 m/s wind the largest loads over the headings are kx V^2 (head wind), ky V^2
  // (beam wind) and kn V^2 / 2 (at 45 degrees); going ahead at 1.5 m/s the surge load's is
  // kx (u + V)^2 (head wind).
  const VesselPreset p = *find_vessel_preset("wam-v");
  const WindLoad load = make_wind_load(p.wind, p.length);
  WindSpec wind;
  wind.speed = 3.0;
  const WaveSpec none;
  const BodyForce rest = mean_weather_load_bound(wind, load, none, p.hull, 0.0);
  EXPECT_NEAR(rest.u, load.kx * 9.0, 1e-12);
  EXPECT_NEAR(rest.v, load.ky * 9.0, 1e-12);
  EXPECT_NEAR(rest.r, load.kn * 9.0 / 2.0, 1e-12);
  EXPECT_NEAR(mean_weather_load_bound(wind, load, none, p.hull, 1.5).u, load.kx * 4.5 * 4.5, 1e-12);
  // A long-crested sea from the north alone: the mean of Newman's drift, sum a_i^2 T_i, on the
  // breadth B_wl heading into it and on the length L_wl across it; no yaw.
  WaveSpec w;
  w.hs = 0.5;
  w.tp = 3.5;
  w.spreading = "none";
  const Sea sea = make_sea(w);
  double sum = 0.0;
  for (int i = 0; i < sea.count; ++i) {
    const auto& c = sea.c[static_cast<std::size_t>(i)];
    sum += c.amplitude * c.amplitude * 0.5 * kSeaWaterDensity * kWaveGravity *
           barrier_reflection(c.k * p.hull.draft);
  }
  const BodyForce drift = mean_weather_load_bound(WindSpec{}, load, w, p.hull, 1.0);
  EXPECT_GT(sum, 0.0);
  EXPECT_NEAR(drift.u, sum * p.hull.waterline_beam, 1e-12 * sum * p.hull.waterline_beam);
  EXPECT_NEAR(drift.v, sum * p.hull.waterline_length, 1e-12 * sum * p.hull.waterline_length);
  EXPECT_EQ(drift.r, 0.0);
  // Calm: nothing.
  const BodyForce calm = mean_weather_load_bound(WindSpec{}, load, none, p.hull, 1.0);
  EXPECT_EQ(calm.u, 0.0);
  EXPECT_EQ(calm.v, 0.0);
  EXPECT_EQ(calm.r, 0.0);
}

// --------------------------------------------------------------------------- weather presets

TEST(WeatherPresets, FroudeScaledToTheVesselAndFullyDevelopedSeas) {
  const auto fresh = find_weather_preset("fresh");
  ASSERT_TRUE(fresh);
  const Weather full = weather_for(*fresh, 6.0, 10.0);  // longer than 5 m: full scale, at 10 m
  EXPECT_DOUBLE_EQ(full.scale, 1.0);
  EXPECT_NEAR(full.wind.speed, 9.35, 1e-12);
  EXPECT_NEAR(full.waves.tp / std::sqrt(full.waves.hs), 4.99, 0.01);  // PM, fully developed
  const Weather half = weather_for(*fresh, 2.5, 10.0);                // s = 0.5
  EXPECT_NEAR(half.wind.speed, 9.35 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(half.waves.hs, 0.5 * full.waves.hs, 1e-12);
  EXPECT_NEAR(half.waves.tp, std::sqrt(0.5) * full.waves.tp, 1e-12);
  EXPECT_FALSE(find_weather_preset("storm"));
  // Every preset on every vessel with wind and hull data loads.
  for (const char* vessel : {"otter", "wam-v"})
    for (const auto& p : weather_presets())
      EXPECT_NO_THROW(default_scenario(
          {std::string("vessel.preset=") + vessel, "environment.weather=" + std::string(p.name)}))
          << vessel << " " << p.name;
  // The waves follow the wind's direction under a preset.
  const Scenario s = default_scenario(
      {"vessel.preset=otter", "environment.weather=breeze", "environment.wind.direction_deg=40"});
  EXPECT_NEAR(s.truth.waves.direction, 40.0 * kDeg, 1e-12);
  EXPECT_GT(s.truth.wind.speed, 0.0);
}

TEST(WeatherPresets, CalmAndZeroWindAndWavesLeaveARunBitForBit) {
  for (const char* vessel : {"otter", "wam-v", "cybership2"}) {
    const std::vector<std::string> base = {std::string("vessel.preset=") + vessel,
                                           "controller.type=los-pid", "duration=20",
                                           "initial_state.y=5", "controller.u_d=0.5"};
    auto with = [&](std::vector<std::string> extra) {
      std::vector<std::string> all = base;
      all.insert(all.end(), extra.begin(), extra.end());
      const Scenario s = default_scenario(all);
      return run_scenario(s);
    };
    const RunArtifacts a = with({});
    const RunArtifacts b =
        with({"environment.weather=calm", "environment.wind.speed=0", "environment.waves.hs=0"});
    ASSERT_EQ(a.recorder->rows(), b.recorder->rows());
    ASSERT_EQ(a.recorder->column_names(), b.recorder->column_names());
    EXPECT_EQ(a.result.final_state.x, b.result.final_state.x) << vessel;
    EXPECT_EQ(a.result.final_state.y, b.result.final_state.y) << vessel;
    EXPECT_EQ(a.result.final_state.psi, b.result.final_state.psi) << vessel;
    EXPECT_EQ(a.result.metrics.iea_ye, b.result.metrics.iea_ye) << vessel;
  }
}

TEST(WeatherPresets, WindAndWavesMoveTheRunAndTheSensorsSeeTheWaveMotion) {
  const std::vector<std::string> base = {"vessel.preset=wam-v",
                                         "controller.type=los-pid",
                                         "duration=60",
                                         "initial_state.y=5",
                                         "controller.u_d=1.5",
                                         "environment.weather=fresh",
                                         "environment.wind.direction_deg=90"};
  const Scenario s = default_scenario(base);
  const RunArtifacts r = run_scenario(s);
  ASSERT_TRUE(controlled(r.result.status)) << run_status_name(r.result.status);
  const auto& cols = r.recorder->column_names();
  for (const char* c : {"wind_speed", "wind_X", "wind_Y", "wind_N", "wave_elevation", "drift_X",
                        "drift_Y", "x_wf", "y_wf", "psi_wf"})
    EXPECT_NE(std::find(cols.begin(), cols.end(), c), cols.end()) << c;
  // With the perfect sensor set the measured position is the slow one plus the wave motion.
  std::vector<std::string> sensed = base;
  sensed.push_back("sensors.preset=perfect");
  sensed.push_back("navigation.filter=none");
  const RunArtifacts p = run_scenario(default_scenario(sensed));
  const auto& pc = p.recorder->column_names();
  auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(pc.begin(), pc.end(), name) - pc.begin());
  };
  const std::size_t x = col("x"), xw = col("x_wf"), xm = col("x_meas");
  ASSERT_LT(xm, pc.size());
  double worst = 0.0, moved = 0.0;
  for (std::size_t i = 0; i < p.recorder->rows(); ++i) {
    const double* row = p.recorder->data().data() + i * pc.size();
    worst = std::max(worst, std::abs(row[xm] - (row[x] + row[xw])));
    moved = std::max(moved, std::abs(row[xw]));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(moved, 0.01);
}

// --------------------------------------------------------------------------------- the WAM-V

TEST(Wamv, OpenLoopSpeedAndTurnAreThoseOfVrxsModel) {
  // Full thrust ahead: 2 x 242.67 N = 51.3 u + 72.4 u^2 (VRX's surge damping).
  const VesselState a = final_state(
      {"vessel.preset=wam-v", "duration=120", "controller.open_loop.tau_u={constant: 1000}"});
  EXPECT_NEAR(a.u, root(72.4, 51.3, -2.0 * 242.67), 1e-6);
  EXPECT_NEAR(a.r, 0.0, 1e-12);
  // The largest yaw moment (yaw priority: T1 = 242.67 N, T2 = -100 N): tau_r = l (T1 - T2),
  // tau_u = T1 + T2. Steady turn of VRX's model (m11 = m22, no added mass):
  //   r = tau_r / N_r, v = -m u r / Y_v, and m v r - X_u u - X_uu u^2 + tau_u = 0.
  const VesselState b = final_state(
      {"vessel.preset=wam-v", "duration=120", "controller.open_loop.tau_r={constant: 1000}"});
  const double l = 1.027135, tu = 242.67 - 100.0, tr = l * (242.67 + 100.0);
  const double r = tr / 400.0;
  const double u = root(72.4, 51.3 + 180.0 * 180.0 * r * r / 40.0, -tu);
  EXPECT_NEAR(b.r, r, 1e-6);
  EXPECT_NEAR(b.u, u, 1e-6);
  EXPECT_NEAR(b.v, -180.0 * u * r / 40.0, 1e-6);
  // The allocation: inside the set the command is applied as given.
  const Scenario s = default_scenario({"vessel.preset=wam-v"});
  ASSERT_TRUE(s.truth.twin);
  const ControllerContext ctx = controller_context(s);
  ASSERT_TRUE(ctx.thrusters);
  EXPECT_NEAR(ctx.achievable({100.0, 50.0}).tau_u, 100.0, 1e-9);
  EXPECT_NEAR(ctx.achievable({2000.0, 0.0}).tau_u, 2.0 * 242.67, 1e-9);
}

TEST(Wamv, FollowsALineUnderEachController) {
  for (const char* type : {"aftc", "los-pid"}) {
    const Scenario s =
        default_scenario({"vessel.preset=wam-v", std::string("controller.type=") + type,
                          "controller.u_d=1.5", "initial_state.y=10", "duration=120"});
    const RunArtifacts r = run_scenario(s);
    EXPECT_TRUE(controlled(r.result.status)) << type << " " << run_status_name(r.result.status);
    EXPECT_LT(std::abs(r.result.final_state.y), 1.0) << type;
  }
}

}  // namespace
