#pragma once
// Waves (docs/model.md, "Waves"): a short-crested random sea of given significant height, peak
// period and mean direction, and what it does to a vessel:
//
//   spectrum     S(w): JONSWAP (DNV-RP-C205, sec. 3.5.5, the form MSS's waveSpectrum.m takes
//                for Hs and w_p) or Pierson-Moskowitz (its gamma = 1 special case, the
//                two-parameter ITTC form in Hs and T_p)
//   spreading    D(theta) = Gamma(1 + n/2) / (sqrt(pi) Gamma(1/2 + n/2)) cos^n(theta - theta_p),
//                |theta - theta_p| <= pi/2 (DNV-RP-C205, sec. 3.5.8), or none (long-crested)
//   realization  N components of equal energy m0/N: the frequencies at the energy centroids of
//                N equal-energy bands of S (so m0 and m1 are those of S), each with a direction
//                drawn from D and a phase from U[0, 2 pi), seeded; deep water, k = w^2 / g.
//   first order  the hull follows the water's horizontal orbital displacement (wavelength long
//                against the hull) and turns with the material line along its axis (a slender
//                body, Jeffery 1922): what the sensors see on top of the slow motion
//   second order Newman's (1974) approximation of the slowly varying drift,
//                F(t) = |sum_i a_i sqrt(T_i) e^{i phi_i}|^2, with the mean drift coefficients T
//                of wall-sided hulls (Faltinsen 1990, ch. 5: rho g / 2 per unit waterline
//                length at full reflection) reflecting the fraction |R|^2 of the wave energy
//                that a thin vertical barrier of the hull's draft d reflects (Ursell 1947:
//                |R| = pi I1(k d) / sqrt(pi^2 I1(k d)^2 + K1(k d)^2)), in surge and sway; no
//                yaw moment.
#include <array>
#include <cstdint>
#include <string>

#include "coxswain/core/params.hpp"
#include "coxswain/core/types.hpp"

namespace coxswain {

/// Gravity (m/s^2) and sea-water density (kg/m^3) of the wave loads.
inline constexpr double kWaveGravity = 9.81;
inline constexpr double kSeaWaterDensity = 1025.0;

/// A sea state: significant height, peak period, mean direction, spectrum, spreading, seed.
struct WaveSpec {
  double hs = 0.0;         ///< significant wave height H_s = 4 sqrt(m0) (m); 0: no waves
  double tp = 0.0;         ///< peak period T_p (s)
  double direction = 0.0;  ///< mean direction the waves come FROM (rad, from north, clockwise)
  std::string spectrum = "jonswap";  ///< jonswap | pierson-moskowitz
  double gamma = 3.3;                ///< JONSWAP peak enhancement factor, in [1, 7]
  std::string spreading = "cosine";  ///< cosine (short-crested) | none (long-crested)
  double spreading_n = 2.0;          ///< the exponent n of cos^n (DNV: 2-4 wind sea, >= 6 swell)
  int components = 32;               ///< harmonic components of the realization
  std::uint64_t seed = 1;            ///< seed of the phases and directions
  /// Whether there are waves.
  bool active() const { return hs > 0.0; }
};

/// The scenario keys of a sea state (environment.waves.<key>).
template <class V>
void visit_params(V& v, WaveSpec& w) {
  v.number("hs", w.hs, Range::nonnegative(), "m", "significant wave height (0: no waves)");
  v.number("tp", w.tp, Range::nonnegative(), "s",
           "peak period; within the spectrum's valid range (docs/model.md, Waves)");
  v.degrees("direction_deg", w.direction, Range::any(),
            "mean direction the waves come FROM, from north, clockwise");
  v.choice("spectrum", w.spectrum, {"jonswap", "pierson-moskowitz"}, "wave spectrum");
  v.number("gamma", w.gamma, Range::closed(1.0, 7.0), "-", "JONSWAP peak enhancement factor");
  v.choice("spreading", w.spreading, {"cosine", "none"},
           "directional spreading: cosine (cos^n about the mean) or none (long-crested)");
  v.number("spreading_n", w.spreading_n, Range::closed(1.0, 30.0), "-",
           "exponent n of the cos^n spreading");
  v.integer("components", w.components, 4, 256, "harmonic components of the sea");
  v.unsigned64("seed", w.seed, "seed of the phases and directions");
}

/// The valid range of T_p / sqrt(H_s) (s / sqrt(m)) for a spectrum: JONSWAP [3.6, 5]
/// (DNV-RP-C205, sec. 3.5.5.5), Pierson-Moskowitz >= 3.6 (the same lower limit: steeper seas
/// break; at 5 and above DNV's gamma is 1, PM's own range).
struct PeakPeriodRange {
  double lo;  ///< lower bound of T_p / sqrt(H_s)
  double hi;  ///< upper bound (infinity: none)
};
PeakPeriodRange peak_period_range(const std::string& spectrum);

/// The spectral density S(w) (m^2 s) of a sea state at w (rad/s).
double wave_spectrum(const WaveSpec& w, double omega);

/// What a hull offers the waves' second-order drift (vessel.hull.*; the preset's).
struct WaveHull {
  double waterline_length = 0.0;  ///< L_wl (m): the side a beam sea meets
  double waterline_beam = 0.0;    ///< B_wl (m): the breadth a head sea meets (all hulls together)
  double draft = 0.0;             ///< d (m)
  /// Whether the hull is described.
  bool known() const { return waterline_length > 0.0 && waterline_beam > 0.0 && draft > 0.0; }
};

template <class V>
void visit_params(V& v, WaveHull& h) {
  v.number("waterline_length", h.waterline_length, Range::nonnegative(), "m",
           "waterline length (the side a beam sea meets)");
  v.number("waterline_beam", h.waterline_beam, Range::nonnegative(), "m",
           "waterline breadth a head sea meets, all hulls together");
  v.number("draft", h.draft, Range::nonnegative(), "m", "draft");
}

/// |R|^2, the share of a deep-water wave's energy that a fixed thin vertical barrier of draft d
/// reflects, at k d (Ursell 1947): pi^2 I1^2 / (pi^2 I1^2 + K1^2); 0 at 0, 1 as k d grows.
double barrier_reflection(double kd);

/// One harmonic component of the sea.
struct WaveComponent {
  double amplitude = 0.0;  ///< a (m)
  double omega = 0.0;      ///< w (rad/s)
  double k = 0.0;          ///< wave number w^2 / g (1/m)
  double towards = 0.0;    ///< direction of propagation (rad, from north, clockwise)
  double phase = 0.0;      ///< phase at t = 0 at the origin (rad)
};

/// The realization of a sea state (header comment); throws std::invalid_argument naming the bad
/// datum (hs, tp outside the spectrum's range, an unknown spectrum or spreading).
struct Sea {
  static constexpr int kMaxComponents = 256;      ///< the most components
  std::array<WaveComponent, kMaxComponents> c{};  ///< the first `count` are used
  int count = 0;                                  ///< components in use
  /// The elevation (m) at time t and the NED point (x, y).
  double elevation(double t, double x, double y) const;
};
Sea make_sea(const WaveSpec& w);

/// The first-order (wave-frequency) motion at the vessel: NED displacement and velocity of the
/// position, heading and yaw rate, and the elevation there.
struct WaveMotion {
  double x = 0.0;          ///< north displacement (m)
  double y = 0.0;          ///< east displacement (m)
  double psi = 0.0;        ///< heading (rad)
  double vx = 0.0;         ///< north velocity (m/s; surge in WeatherAtVessel::motion())
  double vy = 0.0;         ///< east velocity (m/s; sway in WeatherAtVessel::motion())
  double r = 0.0;          ///< yaw rate (rad/s)
  double elevation = 0.0;  ///< the surface's elevation at the vessel (m)
};

/// The sea at a moving vessel, one value per step h (the closed loop's refresh interval, a
/// multiple of the control period): each component's phase
/// phi_i = w_i t - k_i (x cos chi_i + y sin chi_i) + eps_i kept as a phasor, turned each step by
/// the exact rotation w_i h (precomputed) and by the small rotation -k_i (dx cos chi_i + dy
/// sin chi_i) of the vessel's displacement (a Taylor series), and recomputed exactly every 256
/// steps (bounded rounding drift, no trigonometric call in between); the drift loads and the
/// first-order motion read from it. Fixed size, allocation-free.
class SeaAtVessel {
 public:
  SeaAtVessel() = default;
  /// The sea `sea` on hull `hull` (the drift loads are zero for an unknown hull), step h, the
  /// vessel at (x, y) at t = 0.
  SeaAtVessel(const Sea& sea, const WaveHull& hull, double h, double x, double y);
  /// To step j (t = j h), the vessel now at (x, y).
  void advance(long j, double x, double y);
  /// The slowly varying drift loads in body axes at heading (cos psi, sin psi).
  BodyForce drift(double c, double s) const;
  /// The first-order motion at heading (cos psi, sin psi).
  WaveMotion motion(double c, double s) const;

 private:
  void resync(double t, double x, double y);
  int n_ = 0, padded_ = 0;  // components, and their count rounded up to even (zero weights)
  double h_ = 0.0, x_ = 0.0, y_ = 0.0, k_max_ = 0.0;
  // Per component (structure of arrays, two lanes of partial sums in the loops so that they
  // vectorize in a fixed order): the phasor, the direction's cos and sin, the step's rotation,
  // the weights of the sums.
  using Column = std::array<double, Sea::kMaxComponents>;
  Column cos_phi_{}, sin_phi_{}, cx_{}, sx_{};
  Column rot_c_{}, rot_s_{}, kcx_{}, ksx_{};
  Column omega_{}, k_{}, phase_{}, a_{};
  Column ax_{}, ay_{}, awx_{}, awy_{};  // a cos chi, a sin chi, a w cos chi, a w sin chi
  Column drift_x_{}, drift_y_{};        // a sqrt(T) per face
  Column yaw_s2_{}, yaw_c2_{};          // a k / 2 (sin, cos 2 chi)
  Column wyaw_s2_{}, wyaw_c2_{};        // w a k / 2 (sin, cos 2 chi)
};

}  // namespace coxswain
