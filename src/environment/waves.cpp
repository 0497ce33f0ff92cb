#include "coxswain/environment/waves.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "coxswain/core/math.hpp"
#include "coxswain/core/random.hpp"

namespace coxswain {

PeakPeriodRange peak_period_range(const std::string& spectrum) {
  if (spectrum == "jonswap") return {3.6, 5.0};
  return {3.6, std::numeric_limits<double>::infinity()};
}

double wave_spectrum(const WaveSpec& w, double omega) {
  if (!(omega > 0.0) || !(w.tp > 0.0)) return 0.0;
  const double wp = 2.0 * kPi / w.tp;
  const double r = wp / omega, r4 = r * r * r * r;
  // Pierson-Moskowitz in H_s and w_p (DNV-RP-C205, sec. 3.5.5.1).
  const double pm =
      5.0 / 16.0 * w.hs * w.hs * wp * wp * wp * wp / std::pow(omega, 5) * std::exp(-1.25 * r4);
  if (w.spectrum != "jonswap" || w.gamma == 1.0) return pm;
  // JONSWAP (sec. 3.5.5.2): A_gamma S_PM gamma^exp(-(w - w_p)^2 / (2 sigma^2 w_p^2)).
  const double sigma = omega <= wp ? 0.07 : 0.09;
  const double q = (omega - wp) / (sigma * wp);
  return (1.0 - 0.287 * std::log(w.gamma)) * pm * std::pow(w.gamma, std::exp(-0.5 * q * q));
}

double Sea::elevation(double t, double x, double y) const {
  double eta = 0.0;
  for (int i = 0; i < count; ++i) {
    const WaveComponent& w = c[static_cast<std::size_t>(i)];
    eta +=
        w.amplitude *
        std::cos(w.omega * t - w.k * (x * std::cos(w.towards) + y * std::sin(w.towards)) + w.phase);
  }
  return eta;
}

Sea make_sea(const WaveSpec& w) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  need(w.spectrum == "jonswap" || w.spectrum == "pierson-moskowitz",
       "environment.waves.spectrum must be jonswap or pierson-moskowitz");
  need(w.spreading == "cosine" || w.spreading == "none",
       "environment.waves.spreading must be cosine or none");
  need(w.hs > 0.0 && std::isfinite(w.hs), "environment.waves.hs must be a number > 0 (m)");
  need(w.tp > 0.0 && std::isfinite(w.tp), "environment.waves.tp must be a number > 0 (s)");
  need(w.components >= 4 && w.components <= Sea::kMaxComponents,
       "environment.waves.components must be an integer in [4, 256]");
  const PeakPeriodRange range = peak_period_range(w.spectrum);
  const double ratio = w.tp / std::sqrt(w.hs);
  need(ratio >= range.lo && ratio <= range.hi,
       "environment.waves.tp: T_p / sqrt(H_s) = " + std::to_string(ratio) +
           " s/sqrt(m) lies outside the " + w.spectrum + " spectrum's valid range [" +
           std::to_string(range.lo) + ", " +
           (std::isfinite(range.hi) ? std::to_string(range.hi) : std::string("inf")) +
           "] (DNV-RP-C205, sec. 3.5.5): for H_s = " + std::to_string(w.hs) + " m, T_p in [" +
           std::to_string(range.lo * std::sqrt(w.hs)) + ", " +
           (std::isfinite(range.hi) ? std::to_string(range.hi * std::sqrt(w.hs))
                                    : std::string("inf")) +
           "] s");
  // The spectrum on a fine grid from 0.4 w_p (where S is below 1e-8 of its peak) to 12 w_p,
  // its cumulative m0 and m1 by the trapezoidal rule, scaled so that m0 = H_s^2 / 16 exactly.
  const double wp = 2.0 * kPi / w.tp;
  constexpr int kGrid = 24000;
  const double w0 = 0.4 * wp, w1 = 12.0 * wp, dw = (w1 - w0) / kGrid;
  std::vector<double> m0(kGrid + 1, 0.0), m1(kGrid + 1, 0.0);
  double s_prev = wave_spectrum(w, w0);
  for (int j = 1; j <= kGrid; ++j) {
    const double wa = w0 + (j - 1) * dw, wb = w0 + j * dw;
    const double s = wave_spectrum(w, wb);
    m0[static_cast<std::size_t>(j)] = m0[static_cast<std::size_t>(j - 1)] + 0.5 * dw * (s_prev + s);
    m1[static_cast<std::size_t>(j)] =
        m1[static_cast<std::size_t>(j - 1)] + 0.5 * dw * (wa * s_prev + wb * s);
    s_prev = s;
  }
  const double total = m0.back();
  need(total > 0.0, "environment.waves: the spectrum has no energy");
  // Cumulative m0 and m1 at the m0-quantile q (linear within a grid cell).
  auto at = [&](double q, double& c0, double& c1) {
    const double target = q * total;
    const auto it = std::lower_bound(m0.begin(), m0.end(), target);
    const std::size_t j = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - m0.begin()));
    const std::size_t jj = std::min(j, m0.size() - 1);
    const double span = m0[jj] - m0[jj - 1];
    const double f = span > 0.0 ? (target - m0[jj - 1]) / span : 0.0;
    c0 = target;
    c1 = m1[jj - 1] + f * (m1[jj] - m1[jj - 1]);
  };
  // The directional spreading's cumulative distribution on [-pi/2, pi/2].
  constexpr int kDir = 2000;
  std::vector<double> cdf(kDir + 1, 0.0);
  const bool spread = w.spreading == "cosine";
  if (spread) {
    for (int j = 1; j <= kDir; ++j) {
      const double a = -0.5 * kPi + (j - 0.5) * kPi / kDir;
      cdf[static_cast<std::size_t>(j)] =
          cdf[static_cast<std::size_t>(j - 1)] + std::pow(std::cos(a), w.spreading_n);
    }
    for (auto& x : cdf) x /= cdf.back();
  }
  Sea sea;
  sea.count = w.components;
  const int n = w.components;
  const double m0_target = w.hs * w.hs / 16.0;
  const double amplitude = std::sqrt(2.0 * m0_target / n);  // a^2 / 2 = m0 / n each
  Rng rng(splitmix64_mix(w.seed) ^ fnv1a64("waves"));
  const double mean_towards = w.direction + kPi;
  for (int i = 0; i < n; ++i) {
    double a0, a1, b0, b1;
    at(static_cast<double>(i) / n, a0, a1);
    at(static_cast<double>(i + 1) / n, b0, b1);
    WaveComponent& c = sea.c[static_cast<std::size_t>(i)];
    c.amplitude = amplitude;
    c.omega = (b1 - a1) / (b0 - a0);  // the band's energy centroid: m1 of the sea is S's
    c.k = c.omega * c.omega / kWaveGravity;
    // Two draws per component whatever the spreading: the phases do not depend on it.
    c.phase = 2.0 * kPi * rng.uniform01();
    const double u = rng.uniform01();
    double offset = 0.0;
    if (spread) {
      const auto it = std::lower_bound(cdf.begin(), cdf.end(), u);
      const std::size_t j = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - cdf.begin()));
      const std::size_t jj = std::min(j, cdf.size() - 1);
      const double span = cdf[jj] - cdf[jj - 1];
      const double f = span > 0.0 ? (u - cdf[jj - 1]) / span : 0.0;
      offset = -0.5 * kPi + (static_cast<double>(jj - 1) + f) * kPi / kDir;
    }
    c.towards = mean_towards + offset;
  }
  return sea;
}

namespace {
constexpr long kResync = 256;  // periods between exact recomputations of the phasors
}  // namespace

double barrier_reflection(double kd) {
  if (!(kd > 0.0)) return 0.0;
  if (kd > 50.0) return 1.0;  // K1 below 1e-22 of pi I1: full reflection to rounding
  const double i1 = kPi * std::cyl_bessel_i(1.0, kd), k1 = std::cyl_bessel_k(1.0, kd);
  return i1 * i1 / (i1 * i1 + k1 * k1);
}

SeaAtVessel::SeaAtVessel(const Sea& sea, const WaveHull& hull, double h, double x, double y)
    : n_(sea.count), h_(h) {
  const double half_rho_g = 0.5 * kSeaWaterDensity * kWaveGravity;
  for (int i = 0; i < n_; ++i) {
    const auto j = static_cast<std::size_t>(i);
    const WaveComponent& c = sea.c[j];
    omega_[j] = c.omega;
    k_[j] = c.k;
    phase_[j] = c.phase;
    a_[j] = c.amplitude;
    cx_[j] = std::cos(c.towards);
    sx_[j] = std::sin(c.towards);
    kcx_[j] = c.k * cx_[j];
    ksx_[j] = c.k * sx_[j];
    rot_c_[j] = std::cos(c.omega * h);
    rot_s_[j] = std::sin(c.omega * h);
    // Mean drift coefficient per a^2 of a wall-sided face: full reflection's rho g / 2 per
    // metre times the reflected energy fraction of a thin vertical barrier (header comment).
    if (hull.known()) {
      const double reflected = barrier_reflection(c.k * hull.draft);
      drift_x_[j] = c.amplitude * std::sqrt(half_rho_g * reflected * hull.waterline_beam);
      drift_y_[j] = c.amplitude * std::sqrt(half_rho_g * reflected * hull.waterline_length);
    }
    const double half_ak = 0.5 * c.amplitude * c.k;
    yaw_s2_[j] = half_ak * std::sin(2.0 * c.towards);
    yaw_c2_[j] = half_ak * std::cos(2.0 * c.towards);
    wyaw_s2_[j] = c.omega * yaw_s2_[j];
    wyaw_c2_[j] = c.omega * yaw_c2_[j];
    ax_[j] = c.amplitude * cx_[j];
    ay_[j] = c.amplitude * sx_[j];
    awx_[j] = c.omega * ax_[j];
    awy_[j] = c.omega * ay_[j];
    k_max_ = std::max(k_max_, c.k);
  }
  padded_ = n_ + (n_ % 2);
  resync(0.0, x, y);
}

void SeaAtVessel::resync(double t, double x, double y) {
  for (int i = 0; i < n_; ++i) {
    const auto j = static_cast<std::size_t>(i);
    const double phi = omega_[j] * t - k_[j] * (x * cx_[j] + y * sx_[j]) + phase_[j];
    cos_phi_[j] = std::cos(phi);
    sin_phi_[j] = std::sin(phi);
  }
  x_ = x;
  y_ = y;
}

void SeaAtVessel::advance(long step, double x, double y) {
  if (step % kResync == 0) {
    resync(static_cast<double>(step) * h_, x, y);
    return;
  }
  const double dx = x - x_, dy = y - y_;
  x_ = x;
  y_ = y;
  if (k_max_ * std::hypot(dx, dy) < 0.25) {
    // The step's exact rotation, then the displacement's (at most 0.25 rad) by its Taylor
    // series (below 1e-16): no branch, no call, so the loop vectorizes.
    for (int i = 0; i < padded_; ++i) {
      const auto j = static_cast<std::size_t>(i);
      const double d = -(kcx_[j] * dx + ksx_[j] * dy), d2 = d * d;
      const double cd =
          1.0 -
          d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0 * (1.0 - d2 / 90.0))));
      const double sd =
          d * (1.0 -
               d2 / 6.0 *
                   (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0 * (1.0 - d2 / 110.0)))));
      const double rc = rot_c_[j] * cd - rot_s_[j] * sd, rs = rot_s_[j] * cd + rot_c_[j] * sd;
      const double c = cos_phi_[j], s = sin_phi_[j];
      cos_phi_[j] = c * rc - s * rs;
      sin_phi_[j] = s * rc + c * rs;
    }
  } else {
    for (int i = 0; i < n_; ++i) {
      const auto j = static_cast<std::size_t>(i);
      const double d = omega_[j] * h_ - (kcx_[j] * dx + ksx_[j] * dy);
      const double cd = std::cos(d), sd = std::sin(d);
      const double c = cos_phi_[j], s = sin_phi_[j];
      cos_phi_[j] = c * cd - s * sd;
      sin_phi_[j] = s * cd + c * sd;
    }
  }
}

BodyForce SeaAtVessel::drift(double c, double s) const {
  // Newman: F = |sum a_i sqrt(T_i) e^{i phi_i}|^2 per face, the waves that travel towards +x
  // (or +y) pushing that way, those travelling towards -x pushing back (sign(w) = sign(cos b)).
  // Two lanes of partial sums (even and odd components), added at the end: a fixed order.
  double pxc[2] = {}, pxs[2] = {}, nxc[2] = {}, nxs[2] = {};
  double pyc[2] = {}, pys[2] = {}, nyc[2] = {}, nys[2] = {};
  for (int i = 0; i < padded_; i += 2) {
    for (int l = 0; l < 2; ++l) {
      const auto j = static_cast<std::size_t>(i + l);
      const double wx = drift_x_[j] * (cx_[j] * c + sx_[j] * s);  // a sqrt(T) cos(chi - psi)
      const double wy = drift_y_[j] * (sx_[j] * c - cx_[j] * s);  // a sqrt(T) sin(chi - psi)
      const double px = std::max(wx, 0.0), nx = std::min(wx, 0.0);
      const double py = std::max(wy, 0.0), ny = std::min(wy, 0.0);
      pxc[l] += px * cos_phi_[j];
      pxs[l] += px * sin_phi_[j];
      nxc[l] += nx * cos_phi_[j];
      nxs[l] += nx * sin_phi_[j];
      pyc[l] += py * cos_phi_[j];
      pys[l] += py * sin_phi_[j];
      nyc[l] += ny * cos_phi_[j];
      nys[l] += ny * sin_phi_[j];
    }
  }
  auto sq = [](const double* a, const double* b) {
    const double x = a[0] + a[1], y = b[0] + b[1];
    return x * x + y * y;
  };
  return {sq(pxc, pxs) - sq(nxc, nxs), sq(pyc, pys) - sq(nyc, nys), 0.0};
}

WaveMotion SeaAtVessel::motion(double c, double s) const {
  double x[2] = {}, y[2] = {}, vx[2] = {}, vy[2] = {}, ps[2] = {}, pc[2] = {}, rs[2] = {},
         rc[2] = {}, eta[2] = {};
  for (int i = 0; i < padded_; i += 2) {
    for (int l = 0; l < 2; ++l) {
      const auto j = static_cast<std::size_t>(i + l);
      const double cp = cos_phi_[j], sp = sin_phi_[j];
      x[l] += ax_[j] * sp;
      y[l] += ay_[j] * sp;
      vx[l] += awx_[j] * cp;
      vy[l] += awy_[j] * cp;
      ps[l] += yaw_s2_[j] * cp;
      pc[l] += yaw_c2_[j] * cp;
      rs[l] += wyaw_s2_[j] * sp;
      rc[l] += wyaw_c2_[j] * sp;
      eta[l] += a_[j] * cp;
    }
  }
  // psi_wf = -sum (a k / 2) sin(2 (chi - psi)) cos(phi), and its rate.
  const double c2 = c * c - s * s, s2 = 2.0 * s * c;
  WaveMotion m;
  m.x = x[0] + x[1];
  m.y = y[0] + y[1];
  m.vx = vx[0] + vx[1];
  m.vy = vy[0] + vy[1];
  m.psi = -(c2 * (ps[0] + ps[1]) - s2 * (pc[0] + pc[1]));
  m.r = c2 * (rs[0] + rs[1]) - s2 * (rc[0] + rc[1]);
  m.elevation = eta[0] + eta[1];
  return m;
}

}  // namespace coxswain
