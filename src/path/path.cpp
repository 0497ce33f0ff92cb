#include "coxswain/path/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "coxswain/core/math.hpp"

namespace coxswain {

PathPoint StraightLine::eval(double theta) const {
  const double c = std::cos(heading), s = std::sin(heading);
  return {x0 + theta * c, y0 + theta * s, c, s, 0.0, 0.0};
}

PathPoint SineCurve::eval(double theta) const {
  const double a = theta / wavelength;
  const double s = std::sin(a), c = std::cos(a);
  return {x0 + amplitude * s + theta,
          y0 + theta,
          amplitude / wavelength * c + 1.0,
          1.0,
          -amplitude / (wavelength * wavelength) * s,
          0.0};
}

PathPoint CirclePath::eval(double theta) const {
  const double dir = clockwise ? 1.0 : -1.0;  // bearing grows clockwise in NED
  const double phi = start_angle + dir * theta / radius;
  const double c = std::cos(phi), s = std::sin(phi);
  return {cx + radius * c, cy + radius * s, -dir * s, dir * c, -c / radius, -s / radius};
}

PolylinePath::PolylinePath(std::vector<Waypoint> waypoints, double corner_radius)
    : waypoints_(std::move(waypoints)), corner_radius_(corner_radius) {
  if (waypoints_.size() < 2) throw std::invalid_argument("a polyline needs at least 2 waypoints");
  if (!(corner_radius_ >= 0.0) || !std::isfinite(corner_radius_))
    throw std::invalid_argument("corner_radius must be a finite number >= 0");
  const std::size_t n = waypoints_.size();
  std::vector<double> len(n - 1), hx(n - 1), hy(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double dx = waypoints_[i + 1].x - waypoints_[i].x;
    const double dy = waypoints_[i + 1].y - waypoints_[i].y;
    len[i] = std::hypot(dx, dy);
    if (!(len[i] > 1e-9))
      throw std::invalid_argument("waypoints " + std::to_string(i) + " and " +
                                  std::to_string(i + 1) + " coincide (zero-length leg)");
    hx[i] = dx / len[i];
    hy[i] = dy / len[i];
  }
  // Tangent length of each corner's fillet, R tan(alpha/2), capped at half of each adjacent leg.
  std::vector<double> cut(n, 0.0), radius(n, 0.0), turn(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double cross = hx[i - 1] * hy[i] - hy[i - 1] * hx[i];
    const double dot = hx[i - 1] * hx[i] + hy[i - 1] * hy[i];
    const double alpha = std::atan2(cross, dot);  // signed turn angle, + = clockwise in NED
    if (std::abs(alpha) > kPi - 1e-6)
      throw std::invalid_argument("the path reverses at waypoint " + std::to_string(i));
    turn[i] = alpha;
    if (corner_radius_ > 0.0 && std::abs(alpha) > 1e-12) {
      const double t = std::tan(std::abs(alpha) / 2.0);
      const double max_cut = 0.5 * std::min(len[i - 1], len[i]);
      cut[i] = std::min(corner_radius_ * t, max_cut);
      radius[i] = cut[i] / t;
    }
  }
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double start_cut = cut[i], end_cut = cut[i + 1];
    const double line_len = len[i] - start_cut - end_cut;
    segments_.push_back({s, waypoints_[i].x + hx[i] * start_cut,
                         waypoints_[i].y + hy[i] * start_cut, hx[i], hy[i], 0.0});
    s += line_len;
    const double s_in = s;
    if (i + 2 < n && radius[i + 1] > 0.0) {
      const double kappa = (turn[i + 1] > 0 ? 1.0 : -1.0) / radius[i + 1];
      segments_.push_back({s, waypoints_[i + 1].x - hx[i] * end_cut,
                           waypoints_[i + 1].y - hy[i] * end_cut, hx[i], hy[i], kappa});
      s += std::abs(turn[i + 1]) * radius[i + 1];
    }
    if (i + 2 < n) corners_.push_back({s_in, s, radius[i + 1], turn[i + 1]});
  }
  total_length_ = s;
}

PathPoint PolylinePath::eval(double theta) const {
  // Last segment whose start is <= theta (the first one for theta < 0).
  auto it = std::upper_bound(segments_.begin(), segments_.end(), theta,
                             [](double t, const Segment& g) { return t < g.s0; });
  const Segment& g = it == segments_.begin() ? segments_.front() : *(it - 1);
  double ds = theta - g.s0;
  if (g.kappa == 0.0) return {g.x + ds * g.hx, g.y + ds * g.hy, g.hx, g.hy, 0.0, 0.0};
  // Past the end of an arc only happens if the arc is the last segment, which never occurs:
  // every arc is followed by a line. Rotate the start tangent by kappa * ds.
  const double a = g.kappa * ds;
  const double c = std::cos(a), sn = std::sin(a);
  const double tx = g.hx * c - g.hy * sn, ty = g.hx * sn + g.hy * c;
  // Chord from the start: integral of the rotating tangent.
  const double inv_k = 1.0 / g.kappa;
  const double px = g.x + inv_k * (g.hx * sn - g.hy * (1.0 - c));
  const double py = g.y + inv_k * (g.hy * sn + g.hx * (1.0 - c));
  return {px, py, tx, ty, -g.kappa * ty, g.kappa * tx};
}

double PolylinePath::curvature(double theta) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), theta,
                             [](double t, const Segment& g) { return t < g.s0; });
  return (it == segments_.begin() ? segments_.front() : *(it - 1)).kappa;
}

double curvature_at(const Path& path, double theta) {
  struct Visitor {
    double theta;
    double operator()(const StraightLine&) const { return 0.0; }
    double operator()(const CirclePath& c) const {
      return c.radius > 0.0 ? (c.clockwise ? 1.0 : -1.0) / c.radius : 0.0;
    }
    double operator()(const PolylinePath& p) const { return p.curvature(theta); }
    double operator()(const SineCurve& s) const { return coxswain::curvature(s.eval(theta)); }
  };
  return std::visit(Visitor{theta}, path);
}

PathPoint evaluate(const Path& path, double theta) {
  return std::visit([theta](const auto& p) { return p.eval(theta); }, path);
}

const char* path_type_name(const Path& path) {
  switch (path.index()) {
    case 0:
      return "straight";
    case 1:
      return "sine";
    case 2:
      return "circle";
    default:
      return "waypoints";
  }
}

double curvature(const PathPoint& p) {
  const double speed2 = p.dx * p.dx + p.dy * p.dy;
  if (!(speed2 > 0.0)) return 0.0;
  return (p.dx * p.ddy - p.dy * p.ddx) / (speed2 * std::sqrt(speed2));
}

double max_curvature(const Path& path, double lo, double hi, double step) {
  double best = std::abs(curvature(evaluate(path, hi)));
  const double n = std::ceil((hi - lo) / step);
  for (double k = 0; k < n; ++k)
    best = std::max(best, std::abs(curvature(evaluate(path, lo + k * step))));
  return best;
}

double smallest_radius(const Path& path) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (std::holds_alternative<StraightLine>(path)) return kInf;
  if (const auto* c = std::get_if<CirclePath>(&path)) return c->radius;
  if (const auto* sine = std::get_if<SineCurve>(&path)) {
    // One period of the sine's argument theta / lambda holds every curvature it has.
    const double k =
        max_curvature(path, 0.0, 2.0 * kPi * sine->wavelength, 0.01 * sine->wavelength);
    return k > 0.0 ? 1.0 / k : kInf;
  }
  double r = kInf;
  for (const auto& corner : std::get<PolylinePath>(path).corners()) r = std::min(r, corner.radius);
  return r;
}

double nearest_theta(const Path& path, double x, double y, double lo, double hi) {
  constexpr int kScan = 2000;
  double best = lo, best_d2 = INFINITY;
  for (int i = 0; i <= kScan; ++i) {
    const double th = lo + (hi - lo) * i / kScan;
    const PathPoint p = evaluate(path, th);
    const double d2 = square(p.x - x) + square(p.y - y);
    if (d2 < best_d2) best_d2 = d2, best = th;
  }
  for (int k = 0; k < 20; ++k) {  // Newton on g(theta) = (p - q) . p'
    const PathPoint p = evaluate(path, best);
    const double ex = p.x - x, ey = p.y - y;
    const double g = ex * p.dx + ey * p.dy;
    const double dg = p.dx * p.dx + p.dy * p.dy + ex * p.ddx + ey * p.ddy;
    if (!(dg > 1e-12)) break;
    const double next = std::clamp(best - g / dg, lo, hi);
    if (std::abs(next - best) < 1e-12) break;
    best = next;
  }
  return best;
}

double initial_theta(const Path& path, double x, double y) {
  if (const auto* line = std::get_if<StraightLine>(&path))  // exact projection
    return (x - line->x0) * std::cos(line->heading) + (y - line->y0) * std::sin(line->heading);
  if (const auto* circle = std::get_if<CirclePath>(&path)) {
    // Exact: the nearest point has the bearing of (x, y) from the centre. (A bounded search over
    // [0, 2 pi R] clamps at the seam and misses points just either side of start_angle.)
    const double dir = circle->clockwise ? 1.0 : -1.0;
    double a = dir * wrap_to_pi(std::atan2(y - circle->cy, x - circle->cx) - circle->start_angle);
    if (a < 0.0) a += kTwoPi;
    return a * circle->radius;
  }
  if (const auto* poly = std::get_if<PolylinePath>(&path))
    return nearest_theta(path, x, y, 0.0, poly->length());
  const auto& sine = std::get<SineCurve>(path);
  // y_p = theta + y0 and |x_p - theta - x0| <= A: the nearest point lies within this window.
  const double centre = y - sine.y0;
  const double reach = 2.0 * std::abs(sine.amplitude) + std::abs(x - sine.x0 - centre) + 10.0;
  return nearest_theta(path, x, y, centre - reach, centre + reach);
}

}  // namespace coxswain
