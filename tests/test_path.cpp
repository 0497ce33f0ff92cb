// Parametric paths (path/path.hpp) and the path-tangential frame (guidance/path_frame.hpp) against
// closed forms, central differences and geometric facts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "coxswain/core/math.hpp"
#include "coxswain/guidance/path_frame.hpp"
#include "coxswain/path/path.hpp"

using namespace coxswain;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr std::uint64_t kSeed = 977;
constexpr int kRandomCases = 500;

// Rounding of one path evaluation: a few operations and one sin/cos per coordinate, each < 1 ulp.
constexpr double kEvalUlps = 8.0;
// Comparisons of two evaluations of the same closed form, written differently.
constexpr double kFewUlps = 8.0 * kEps;

// Central-difference step. With |p| <= ~300 m and |p'''| <= ~1e-3 the rounding term
// (kEvalUlps eps |p| / h) and the truncation term (h^2 |p'''| / 6) are both below 1e-9.
constexpr double kFdStep = 1e-3;

// nearest_theta stops its Newton iteration when a step falls below 1e-12 (in theta), without
// taking it: the answer may lie that far from the exact minimiser.
constexpr double kNewtonThetaStep = 1e-12;

/// Error bound of (f(t + h) - f(t - h)) / (2h) as an estimate of f'(t): truncation h^2/6 sup|f'''|,
/// rounding of the two evaluations kEvalUlps eps sup|f| / h, and the rounding of t +- h, which
/// changes the effective step by eps (|t| + h), i.e. a relative error eps (|t| + h) / h of f'.
double central_difference_tol(double h, double t, double sup_f3, double sup_f, double sup_f1) {
  return h * h / 6.0 * sup_f3 + kEvalUlps * kEps * sup_f / h +
         kEps * (std::abs(t) + h) * sup_f1 / h;
}

struct Vec2 {
  double x, y;
};
Vec2 pos(const PathPoint& p) {
  return {p.x, p.y};
}
Vec2 tangent(const PathPoint& p) {
  return {p.dx, p.dy};
}
double norm(Vec2 a) {
  return std::hypot(a.x, a.y);
}
double dist(Vec2 a, Vec2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

/// Checks p' against central differences of p and p'' against central differences of p'.
/// sup3, sup4: bounds of |p'''| and |p''''| on the path; sup_p, sup_d1, sup_d2: of |p|, |p'|,
/// |p''|.
void expect_derivatives_match_central_differences(const Path& path, double theta, double sup3,
                                                  double sup4, double sup_p, double sup_d1,
                                                  double sup_d2) {
  const double h = kFdStep;
  const PathPoint p = evaluate(path, theta);
  const PathPoint a = evaluate(path, theta + h);
  const PathPoint b = evaluate(path, theta - h);
  const double tol1 = central_difference_tol(h, theta, sup3, sup_p, sup_d1);
  const double tol2 = central_difference_tol(h, theta, sup4, sup_d1, sup_d2);
  EXPECT_NEAR(p.dx, (a.x - b.x) / (2 * h), tol1);
  EXPECT_NEAR(p.dy, (a.y - b.y) / (2 * h), tol1);
  EXPECT_NEAR(p.ddx, (a.dx - b.dx) / (2 * h), tol2);
  EXPECT_NEAR(p.ddy, (a.dy - b.dy) / (2 * h), tol2);
}

}  // namespace

// ---------------------------------------------------------------------------- straight line

TEST(PathStraightLine, ClosedFormCentralDifferencesUnitSpeed) {
  const StraightLine line{12.0, -7.0, 0.7};
  const Path path = line;
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> th(-300.0, 300.0);
  for (int i = 0; i < kRandomCases; ++i) {
    const double t = th(rng);
    const PathPoint p = evaluate(path, t);
    const double tol = kFewUlps * (std::abs(t) + 20.0);
    EXPECT_NEAR(p.x, 12.0 + t * std::cos(0.7), tol);
    EXPECT_NEAR(p.y, -7.0 + t * std::sin(0.7), tol);
    EXPECT_NEAR(p.dx, std::cos(0.7), kFewUlps);
    EXPECT_NEAR(p.dy, std::sin(0.7), kFewUlps);
    EXPECT_EQ(p.ddx, 0.0);
    EXPECT_EQ(p.ddy, 0.0);
    EXPECT_NEAR(norm(tangent(p)), 1.0, kFewUlps);  // arc length
    expect_derivatives_match_central_differences(path, t, 0.0, 0.0, 320.0, 1.0, 0.0);
  }
  EXPECT_STREQ(path_type_name(path), "straight");
}

// ------------------------------------------------------------------------- the paper's curve

TEST(PathSineCurve, PaperCurveClosedFormAndCentralDifferences) {
  constexpr double A = 20.0, lambda = 20.0;  // Sec. 6.1.2: p = [20 sin(theta/20) + theta, theta]
  const SineCurve sine{A, lambda, 0.0, 0.0};
  const Path path = sine;
  constexpr double kThetaRange = 200.0;
  // |p| <= |theta| sqrt(2) + A; |p'| <= sqrt((A/lambda + 1)^2 + 1); |p''| <= A/lambda^2;
  // |p'''| <= A/lambda^3; |p''''| <= A/lambda^4.
  const double sup_p = std::sqrt(2.0) * kThetaRange + A + 1.0;
  const double sup_d1 = std::hypot(A / lambda + 1.0, 1.0);
  std::mt19937_64 rng(kSeed + 1);
  std::uniform_real_distribution<double> th(-kThetaRange, kThetaRange);
  for (int i = 0; i < kRandomCases; ++i) {
    const double t = th(rng);
    SCOPED_TRACE(t);
    const PathPoint p = evaluate(path, t);
    EXPECT_NEAR(p.x, 20.0 * std::sin(t / 20.0) + t, kFewUlps * sup_p);
    EXPECT_NEAR(p.y, t, kFewUlps * sup_p);
    EXPECT_NEAR(p.dx, std::cos(t / 20.0) + 1.0, kFewUlps * sup_d1);
    EXPECT_NEAR(p.dy, 1.0, kFewUlps);
    EXPECT_NEAR(p.ddx, -std::sin(t / 20.0) / 20.0, kFewUlps);
    EXPECT_NEAR(p.ddy, 0.0, kFewUlps);
    // theta is not arc length here: |p'|^2 = (cos(theta/20) + 1)^2 + 1
    EXPECT_NEAR(norm(tangent(p)), std::hypot(std::cos(t / 20.0) + 1.0, 1.0), kFewUlps * sup_d1);
    expect_derivatives_match_central_differences(path, t, A / std::pow(lambda, 3),
                                                 A / std::pow(lambda, 4), sup_p, sup_d1,
                                                 A / (lambda * lambda));
  }
  // offset translates the curve
  const Path shifted = SineCurve{A, lambda, 5.0, -3.0};
  const PathPoint q = evaluate(shifted, 7.0), q0 = evaluate(path, 7.0);
  EXPECT_NEAR(q.x - q0.x, 5.0, kFewUlps * sup_p);
  EXPECT_NEAR(q.y - q0.y, -3.0, kFewUlps * sup_p);
}

// ---------------------------------------------------------------------------------- circle

TEST(PathCircle, BothDirectionsClosedFormRadiusCurvatureCentralDifferences) {
  constexpr double R = 50.0, cx = 10.0, cy = -20.0, phi0 = 0.4;
  constexpr double kThetaRange = 500.0;  // beyond one lap (2 pi R = 314 m)
  const double sup_p = std::hypot(cx, cy) + R;
  for (bool cw : {true, false}) {
    SCOPED_TRACE(cw ? "clockwise" : "counter-clockwise");
    const Path path = CirclePath{cx, cy, R, phi0, cw};
    const double dir = cw ? 1.0 : -1.0;
    std::mt19937_64 rng(kSeed + 2);
    std::uniform_real_distribution<double> th(-kThetaRange, kThetaRange);
    for (int i = 0; i < kRandomCases; ++i) {
      const double t = th(rng);
      const PathPoint p = evaluate(path, t);
      const double phi = phi0 + dir * t / R;  // bearing from the centre grows clockwise
      const double tol = kFewUlps * (sup_p + std::abs(phi) * R);
      EXPECT_NEAR(p.x, cx + R * std::cos(phi), tol);
      EXPECT_NEAR(p.y, cy + R * std::sin(phi), tol);
      EXPECT_NEAR(p.dx, -dir * std::sin(phi), kFewUlps * (1.0 + std::abs(phi)));
      EXPECT_NEAR(p.dy, dir * std::cos(phi), kFewUlps * (1.0 + std::abs(phi)));
      EXPECT_NEAR(dist(pos(p), {cx, cy}), R, tol);
      EXPECT_NEAR(norm(tangent(p)), 1.0, kFewUlps);      // arc length
      EXPECT_NEAR(curvature(p), dir / R, kFewUlps / R);  // + = clockwise (NED), path.hpp
      expect_derivatives_match_central_differences(path, t, 1.0 / (R * R), 1.0 / (R * R * R), sup_p,
                                                   1.0, 1.0 / R);
    }
    // one lap returns to the start
    const PathPoint s0 = evaluate(path, 0.0), s1 = evaluate(path, kTwoPi * R);
    EXPECT_NEAR(dist(pos(s0), pos(s1)), 0.0, kFewUlps * sup_p * kTwoPi);
  }
  // NED sense: starting due north of the centre, clockwise heads east (+y), counter-clockwise west
  const PathPoint north_cw = evaluate(CirclePath{0, 0, R, 0.0, true}, 0.0);
  EXPECT_NEAR(north_cw.x, R, kFewUlps * R);
  EXPECT_NEAR(north_cw.dy, 1.0, kFewUlps);
  const PathPoint north_ccw = evaluate(CirclePath{0, 0, R, 0.0, false}, 0.0);
  EXPECT_NEAR(north_ccw.dy, -1.0, kFewUlps);
  // a quarter lap clockwise from north ends due east of the centre
  const PathPoint east = evaluate(CirclePath{0, 0, R, 0.0, true}, kPi / 2 * R);
  EXPECT_NEAR(east.x, 0.0, kFewUlps * R);
  EXPECT_NEAR(east.y, R, kFewUlps * R);
}

// -------------------------------------------------------------------------------- polyline

namespace {

/// Independent construction of a filleted polyline from plane geometry: each corner with turn
/// alpha gets an arc of radius R tangent to both legs at distance R tan(|alpha|/2) from the
/// waypoint, centred on the inner side. Valid while no fillet is capped by a short leg.
struct ReferencePolyline {
  struct Piece {
    double s0, s1;
    bool arc;
    Vec2 start, dir;    // line: start point and unit direction
    Vec2 centre;        // arc
    double sigma, R;    // arc: +1 clockwise (NED), radius
    Vec2 start_radial;  // arc: centre -> arc start
  };
  std::vector<Piece> pieces;
  std::vector<double> junctions;  // arc length of every line/arc junction
  double length = 0.0;
  double sum_legs = 0.0;

  ReferencePolyline(const std::vector<PolylinePath::Waypoint>& w, double R) {
    const std::size_t n = w.size();
    std::vector<Vec2> h(n - 1);
    std::vector<double> len(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      len[i] = std::hypot(w[i + 1].x - w[i].x, w[i + 1].y - w[i].y);
      h[i] = {(w[i + 1].x - w[i].x) / len[i], (w[i + 1].y - w[i].y) / len[i]};
      sum_legs += len[i];
    }
    std::vector<double> cut(n, 0.0), alpha(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      alpha[i] = wrap_to_pi(std::atan2(h[i].y, h[i].x) - std::atan2(h[i - 1].y, h[i - 1].x));
      cut[i] = R * std::tan(std::abs(alpha[i]) / 2.0);
    }
    double s = 0.0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const Vec2 a{w[i].x + h[i].x * cut[i], w[i].y + h[i].y * cut[i]};
      const double line_len = len[i] - cut[i] - cut[i + 1];
      const bool last = i + 2 == n;
      pieces.push_back({s, last ? INFINITY : s + line_len, false, a, h[i], {}, 0, 0, {}});
      s += line_len;
      if (!last && R > 0.0 && alpha[i + 1] != 0.0) {
        junctions.push_back(s);
        const double sigma = alpha[i + 1] > 0 ? 1.0 : -1.0;
        const Vec2 t0{w[i + 1].x - h[i].x * cut[i + 1], w[i + 1].y - h[i].y * cut[i + 1]};
        // inner normal: right of the leg, (-hy, hx), for a clockwise turn; left otherwise
        const Vec2 inner{-sigma * h[i].y, sigma * h[i].x};
        const Vec2 c{t0.x + R * inner.x, t0.y + R * inner.y};
        const double arc_len = std::abs(alpha[i + 1]) * R;
        pieces.push_back({s, s + arc_len, true, {}, {}, c, sigma, R, {t0.x - c.x, t0.y - c.y}});
        s += arc_len;
        junctions.push_back(s);
      }
    }
    pieces.front().s0 = -INFINITY;
    length = s;
  }

  PathPoint eval(double theta) const {
    const Piece* g = &pieces.back();
    for (const Piece& q : pieces)
      if (theta < q.s1) {
        g = &q;
        break;
      }
    if (!g->arc) {
      const double ds = theta - (g == &pieces.front() ? 0.0 : g->s0);
      return {g->start.x + ds * g->dir.x, g->start.y + ds * g->dir.y, g->dir.x, g->dir.y, 0, 0};
    }
    const double b = g->sigma * (theta - g->s0) / g->R;  // rotation of the radial vector
    const double c = std::cos(b), sn = std::sin(b);
    const Vec2 rad{g->start_radial.x * c - g->start_radial.y * sn,
                   g->start_radial.x * sn + g->start_radial.y * c};
    // tangent = radial rotated by +90 deg (clockwise) for sigma = +1, -90 deg for sigma = -1
    const Vec2 t{-g->sigma * rad.y / g->R, g->sigma * rad.x / g->R};
    return {g->centre.x + rad.x,    g->centre.y + rad.y,   t.x, t.y,
            -rad.x / (g->R * g->R), -rad.y / (g->R * g->R)};
  }
};

// North 100 m, east 100 m (90 deg clockwise turn), then north-east 80 m (45 deg counter-clockwise),
// then south-east 60 m (90 deg clockwise). No fillet is capped for R up to 2 * 40 / tan(45) = 40.
const std::vector<PolylinePath::Waypoint> kWaypoints = {
    {0.0, 0.0},
    {100.0, 0.0},
    {100.0, 100.0},
    {100.0 + 80.0 * std::sqrt(0.5), 100.0 + 80.0 * std::sqrt(0.5)},
    {100.0 + 80.0 * std::sqrt(0.5) - 60.0 * std::sqrt(0.5),
     100.0 + 80.0 * std::sqrt(0.5) + 60.0 * std::sqrt(0.5)}};
const double kTurns[] = {kPi / 2, -kPi / 4, kPi / 2};
constexpr double kCornerRadius = 15.0;
constexpr double kPolySupP = 400.0;  // |p| on [-50, length + 50]

}  // namespace

TEST(PathPolyline, FilletedMatchesPlaneGeometryAndCentralDifferences) {
  const PolylinePath poly(kWaypoints, kCornerRadius);
  const Path path = poly;
  const ReferencePolyline ref(kWaypoints, kCornerRadius);
  std::mt19937_64 rng(kSeed + 3);
  std::uniform_real_distribution<double> th(-50.0, poly.length() + 50.0);  // incl. extensions
  const double R = kCornerRadius;
  for (int i = 0; i < 4 * kRandomCases; ++i) {
    const double t = th(rng);
    SCOPED_TRACE(t);
    const PathPoint p = evaluate(path, t);
    const PathPoint q = ref.eval(t);
    const double tol = kFewUlps * kPolySupP;
    EXPECT_NEAR(p.x, q.x, tol);
    EXPECT_NEAR(p.y, q.y, tol);
    EXPECT_NEAR(p.dx, q.dx, kFewUlps * kPolySupP / R);
    EXPECT_NEAR(p.dy, q.dy, kFewUlps * kPolySupP / R);
    EXPECT_NEAR(p.ddx, q.ddx, kFewUlps * kPolySupP / (R * R));
    EXPECT_NEAR(p.ddy, q.ddy, kFewUlps * kPolySupP / (R * R));
    EXPECT_NEAR(norm(tangent(p)), 1.0, kFewUlps * kPolySupP / R);  // arc length, also on fillets
    const bool near_junction = std::any_of(ref.junctions.begin(), ref.junctions.end(),
                                           [&](double s) { return std::abs(t - s) < 2 * kFdStep; });
    if (!near_junction)  // p'' jumps at a junction: central differences straddling it are O(h)
      expect_derivatives_match_central_differences(path, t, 1.0 / (R * R), 1.0 / (R * R * R),
                                                   kPolySupP, 1.0, 1.0 / R);
  }
}

TEST(PathPolyline, FilletedEndpointsLengthAndCornerClearance) {
  const PolylinePath poly(kWaypoints, kCornerRadius);
  const Path path = poly;
  const double R = kCornerRadius;
  // passes through the first and the last waypoint
  const PathPoint first = evaluate(path, 0.0), last = evaluate(path, poly.length());
  EXPECT_NEAR(dist(pos(first), {kWaypoints.front().x, kWaypoints.front().y}), 0.0,
              kFewUlps * kPolySupP);
  EXPECT_NEAR(dist(pos(last), {kWaypoints.back().x, kWaypoints.back().y}), 0.0,
              kFewUlps * kPolySupP);
  // total length = sum of legs - per corner (2 R tan(|a|/2) - R |a|)
  double expected = 100.0 + 100.0 + 80.0 + 60.0;
  for (double a : kTurns) expected -= 2.0 * R * std::tan(std::abs(a) / 2.0) - R * std::abs(a);
  EXPECT_NEAR(poly.length(), expected, kFewUlps * kPolySupP);
  // the fillet's midpoint lies on the corner's bisector at R (sec(a/2) - 1) from the waypoint
  double s = 0.0;
  for (std::size_t c = 0; c < 3; ++c) {
    const double leg =
        dist({kWaypoints[c].x, kWaypoints[c].y}, {kWaypoints[c + 1].x, kWaypoints[c + 1].y});
    const double a = std::abs(kTurns[c]);
    const double cut_in = R * std::tan(a / 2.0);
    const double cut_prev = c == 0 ? 0.0 : R * std::tan(std::abs(kTurns[c - 1]) / 2.0);
    s += leg - cut_prev - cut_in;  // start of fillet c
    const PathPoint mid = evaluate(path, s + 0.5 * a * R);
    EXPECT_NEAR(dist(pos(mid), {kWaypoints[c + 1].x, kWaypoints[c + 1].y}),
                R * (1.0 / std::cos(a / 2.0) - 1.0), kFewUlps * kPolySupP);
    s += a * R;
  }
  EXPECT_NEAR(s + 60.0 - R * std::tan(std::abs(kTurns[2]) / 2.0), poly.length(),
              kFewUlps * kPolySupP);
  EXPECT_EQ(poly.corner_radius(), R);
  EXPECT_EQ(poly.waypoints().size(), kWaypoints.size());
  EXPECT_STREQ(path_type_name(path), "waypoints");
}

namespace {
/// Dense scan of a unit-speed path. Always: |p(s+ds) - p(s)| <= ds (|p'| = 1 makes p 1-Lipschitz,
/// so no position jump). If `tangent_continuous`: |p(s+ds) - p(s) - ds t(s)| <= kappa ds^2 / 2 and
/// |t(s+ds) - t(s)| <= kappa ds (no kink anywhere). Rounding: positions carry a few ulps of |p|;
/// tangents a few ulps plus the rounding of the fillet's angle kappa (s - s0), eps |s| kappa.
void expect_continuous(const Path& path, double lo, double hi, double kappa_max,
                       bool tangent_continuous) {
  constexpr double kScanStep = 1e-3;
  const double pos_round = 2.0 * kFewUlps * kPolySupP;
  const double tan_tol = kappa_max * kScanStep + kFewUlps * (1.0 + kPolySupP * kappa_max);
  PathPoint prev = evaluate(path, lo);
  const long n = static_cast<long>((hi - lo) / kScanStep);
  for (long k = 1; k <= n; ++k) {
    const double s = lo + k * kScanStep;
    const PathPoint p = evaluate(path, s);
    const double ds = s - (lo + (k - 1) * kScanStep);
    ASSERT_LE(dist(pos(p), pos(prev)), ds + pos_round) << "position jump at s = " << s;
    if (tangent_continuous) {
      const Vec2 dev{p.x - prev.x - ds * prev.dx, p.y - prev.y - ds * prev.dy};
      ASSERT_LE(norm(dev), kappa_max * ds * ds / 2.0 + pos_round) << "kink at s = " << s;
      ASSERT_LE(dist(tangent(p), tangent(prev)), tan_tol) << "tangent kink at s = " << s;
    }
    prev = p;
  }
}
}  // namespace

TEST(PathPolyline, TangentContinuousAtEveryJunctionWhenFilleted) {
  const PolylinePath poly(kWaypoints, kCornerRadius);
  const Path path = poly;
  const ReferencePolyline ref(kWaypoints, kCornerRadius);
  ASSERT_EQ(ref.junctions.size(), 6u);  // three fillets, two ends each
  // at each junction, from either side, within one step of curvature plus rounding
  constexpr double kDelta = 1e-6;
  for (double s : ref.junctions) {
    SCOPED_TRACE(s);
    const PathPoint a = evaluate(path, s - kDelta), b = evaluate(path, s + kDelta);
    const double tol_t = 2.0 * kDelta / kCornerRadius + kFewUlps * kPolySupP / kCornerRadius;
    EXPECT_LE(dist(tangent(a), tangent(b)), tol_t);
    EXPECT_LE(dist(pos(a), pos(b)), 2.0 * kDelta + kFewUlps * kPolySupP);
  }
  expect_continuous(path, -10.0, poly.length() + 10.0, 1.0 / kCornerRadius, true);
}

TEST(PathPolyline, CappedFilletsOnShortLegsStayContinuous) {
  // legs of 10 m with 90 deg turns and R = 20: R tan(45 deg) = 20 > 10 / 2, so each fillet is
  // capped at 5 m and its radius shrinks to 5 / tan(45 deg) = 5; the middle leg keeps no line.
  const std::vector<PolylinePath::Waypoint> w = {{0, 0}, {10, 0}, {10, 10}, {20, 10}};
  const PolylinePath poly(w, 20.0);
  constexpr double kCappedRadius = 5.0;
  EXPECT_NEAR(poly.length(), 30.0 - 2.0 * (2.0 * kCappedRadius - kCappedRadius * kPi / 2.0),
              kFewUlps * kPolySupP);
  const Path path = poly;
  expect_continuous(path, -5.0, poly.length() + 5.0, 1.0 / kCappedRadius, true);
  EXPECT_NEAR(dist(pos(evaluate(path, poly.length())), {20, 10}), 0.0, kFewUlps * kPolySupP);
}

TEST(PathPolyline, SharpCornersPassThroughEveryWaypoint) {
  const PolylinePath poly(kWaypoints, 0.0);
  const Path path = poly;
  EXPECT_NEAR(poly.length(), 340.0, kFewUlps * kPolySupP);  // sum of legs
  double s = 0.0;
  for (std::size_t i = 0; i < kWaypoints.size(); ++i) {
    SCOPED_TRACE(i);
    const PathPoint p = evaluate(path, s);
    EXPECT_NEAR(dist(pos(p), {kWaypoints[i].x, kWaypoints[i].y}), 0.0, kFewUlps * kPolySupP);
    if (i + 1 < kWaypoints.size()) {
      const double leg =
          dist({kWaypoints[i].x, kWaypoints[i].y}, {kWaypoints[i + 1].x, kWaypoints[i + 1].y});
      // on the leg: the leg's direction, unit speed, no curvature
      const PathPoint m = evaluate(path, s + 0.5 * leg);
      EXPECT_NEAR(m.dx, (kWaypoints[i + 1].x - kWaypoints[i].x) / leg, kFewUlps);
      EXPECT_NEAR(m.dy, (kWaypoints[i + 1].y - kWaypoints[i].y) / leg, kFewUlps);
      EXPECT_EQ(m.ddx, 0.0);
      EXPECT_EQ(m.ddy, 0.0);
      expect_derivatives_match_central_differences(path, s + 0.5 * leg, 0.0, 0.0, kPolySupP, 1.0,
                                                   0.0);
      s += leg;
    }
  }
  expect_continuous(path, -10.0, poly.length() + 10.0, 0.0, false);  // position only: kinks
  // beyond both ends the first and last legs extend straight
  const PathPoint before = evaluate(path, -10.0), after = evaluate(path, poly.length() + 10.0);
  EXPECT_NEAR(before.x, -10.0, kFewUlps * kPolySupP);
  EXPECT_NEAR(before.y, 0.0, kFewUlps * kPolySupP);
  EXPECT_NEAR(dist(pos(after), {kWaypoints.back().x, kWaypoints.back().y}), 10.0,
              kFewUlps * kPolySupP);
}

TEST(PathPolyline, DegenerateGeometryRejected) {
  using W = std::vector<PolylinePath::Waypoint>;
  EXPECT_THROW(PolylinePath(W{}, 5.0), std::invalid_argument);
  EXPECT_THROW(PolylinePath(W{{1, 1}}, 5.0), std::invalid_argument);
  EXPECT_THROW(PolylinePath(W{{0, 0}, {0, 0}}, 5.0), std::invalid_argument);
  EXPECT_THROW(PolylinePath(W{{0, 0}, {10, 0}, {10, 0}, {20, 5}}, 5.0), std::invalid_argument);
  EXPECT_THROW(PolylinePath(W{{0, 0}, {10, 0}, {10, 0}, {20, 5}}, 0.0), std::invalid_argument);
  EXPECT_THROW(PolylinePath(W{{0, 0}, {10, 0}}, -1.0), std::invalid_argument);
  EXPECT_THROW(PolylinePath(W{{0, 0}, {10, 0}}, std::nan("")), std::invalid_argument);
  EXPECT_THROW(PolylinePath(W{{0, 0}, {10, 0}}, INFINITY), std::invalid_argument);
  // 180 degree reversal, back onto itself and short of the start, with and without fillets
  EXPECT_THROW(PolylinePath(W{{0, 0}, {10, 0}, {0, 0}}, 2.0), std::invalid_argument);
  EXPECT_THROW(PolylinePath(W{{0, 0}, {10, 0}, {5, 0}}, 0.0), std::invalid_argument);
  EXPECT_THROW(PolylinePath(W{{0, 0}, {10, 10}, {20, 20}, {-5, -5}}, 1.0), std::invalid_argument);
  // accepted: two waypoints, collinear waypoints (no turn), a sharp but not reversing turn
  EXPECT_NO_THROW(PolylinePath(W{{0, 0}, {10, 0}}, 5.0));
  EXPECT_NO_THROW(PolylinePath(W{{0, 0}, {10, 0}, {20, 0}}, 5.0));
  EXPECT_NO_THROW(PolylinePath(W{{0, 0}, {10, 0}, {0, 1}}, 1.0));  // about 174 deg
}

// ------------------------------------------------------------------------------- nearest point

TEST(PathNearest, StraightLineExactProjection) {
  const StraightLine line{3.0, -4.0, -2.1};
  const Path path = line;
  std::mt19937_64 rng(kSeed + 4);
  std::uniform_real_distribution<double> q(-200.0, 200.0);
  const double c = std::cos(-2.1), s = std::sin(-2.1);
  for (int i = 0; i < kRandomCases; ++i) {
    const double x = q(rng), y = q(rng);
    const double tol = kFewUlps * 400.0;
    const double th = initial_theta(path, x, y);
    EXPECT_NEAR(th, (x - 3.0) * c + (y + 4.0) * s, tol);
    const PathPoint p = evaluate(path, th);
    EXPECT_NEAR((x - p.x) * p.dx + (y - p.y) * p.dy, 0.0, 2.0 * tol);  // residual orthogonal
    // the generic search (scan + Newton) finds the same point
    EXPECT_NEAR(nearest_theta(path, x, y, th - 50.0, th + 70.0), th, 2.0 * tol);
  }
}

TEST(PathNearest, CircleReturnsTheAngleOfThePoint) {
  constexpr double R = 50.0, cx = 10.0, cy = -20.0, phi0 = 0.4;
  std::mt19937_64 rng(kSeed + 5);
  std::uniform_real_distribution<double> bearing(-kPi, kPi), range(1.0, 150.0);
  std::vector<double> bearings;
  for (int i = 0; i < kRandomCases; ++i) bearings.push_back(bearing(rng));
  // points just before and just after the start bearing, where the parameter wraps from 2 pi R
  // back to 0
  for (double off : {-1e-2, -1e-3, -2e-4, -1e-6, 0.0, 1e-6, 2e-4, 1e-3})
    bearings.push_back(phi0 + off);
  for (bool cw : {true, false}) {
    const Path path = CirclePath{cx, cy, R, phi0, cw};
    for (double b : bearings) {
      const double d = range(rng);
      const double x = cx + d * std::cos(b), y = cy + d * std::sin(b);
      SCOPED_TRACE(testing::Message() << (cw ? "cw" : "ccw") << " bearing " << b << " d " << d);
      const double th = initial_theta(path, x, y);
      EXPECT_GE(th, 0.0);
      EXPECT_LE(th, kTwoPi * R);  // one lap
      const PathPoint p = evaluate(path, th);
      // the nearest point of a circle is the radial projection: same bearing from the centre.
      // Error: rounding of the coordinates (eps (|c| + d)) seen from the centre at distance d, of
      // the bearing phi0 + theta/R (eps (|phi0| + 2 pi)), and nearest_theta's Newton stopping
      // step in theta, seen from the centre.
      const double angle_tol = kFewUlps * ((std::hypot(cx, cy) + d + R) / std::min(d, R) + kTwoPi) +
                               kNewtonThetaStep / R;
      EXPECT_NEAR(wrap_to_pi(std::atan2(p.y - cy, p.x - cx) - b), 0.0, angle_tol);
      EXPECT_NEAR(dist(pos(p), {x, y}), std::abs(d - R), angle_tol * R);
    }
  }
}

TEST(PathNearest, SineCurveFirstOrderOptimalAndBeatsDenseScan) {
  const SineCurve sine{20.0, 20.0, 0.0, 0.0};
  const Path path = sine;
  std::mt19937_64 rng(kSeed + 6);
  std::uniform_real_distribution<double> q(-100.0, 100.0);
  constexpr double kDenseStep = 1e-2;  // dense scan spacing in theta
  for (int i = 0; i < 200; ++i) {
    const double x = q(rng), y = q(rng);
    SCOPED_TRACE(testing::Message() << "q = (" << x << ", " << y << ")");
    const double th = initial_theta(path, x, y);
    const PathPoint p = evaluate(path, th);
    const double ex = p.x - x, ey = p.y - y;
    const double d = std::hypot(ex, ey);
    // first-order optimality: g = (p - q) . p' = 0 up to rounding of the products (|p - q| |p'|
    // eps each) and the Newton stopping step (1e-12 in theta times g' <= |p'|^2 + |p - q||p''|)
    const double sup_d1 = std::hypot(2.0, 1.0);
    const double g_tol =
        kFewUlps * (std::abs(p.x) + std::abs(x) + std::abs(p.y) + std::abs(y)) * sup_d1 +
        1e-12 * (sup_d1 * sup_d1 + d / 20.0);
    EXPECT_NEAR(ex * p.dx + ey * p.dy, 0.0, g_tol);
    // a local minimum: g' = |p'|^2 + (p - q) . p'' > 0
    EXPECT_GT(p.dx * p.dx + p.dy * p.dy + ex * p.ddx + ey * p.ddy, 0.0);
    // global: no point of a dense scan is nearer. The nearest point has |y_p - y| <= d0 with
    // d0 the distance to the point at theta = y, so the scan covers theta in y +- (d0 + margin).
    const PathPoint at_y = evaluate(path, y);
    const double window = std::hypot(at_y.x - x, at_y.y - y) + 1.0;
    double best = INFINITY;
    for (double t = y - window; t <= y + window; t += kDenseStep) {
      const PathPoint s = evaluate(path, t);
      best = std::min(best, std::hypot(s.x - x, s.y - y));
    }
    EXPECT_LE(d, best + kFewUlps * 400.0);
  }
}

TEST(PathNearest, PolylineProjectionOntoALeg) {
  const PolylinePath poly(kWaypoints, kCornerRadius);
  const Path path = poly;
  // 7 m east of the first leg's midpoint (to the right of a north-bound leg): nearest is (50, 0)
  const double th = initial_theta(path, 50.0, 7.0);
  // on a leg g(theta) is linear with g' = 1: Newton lands on the projection up to rounding
  const double tol = kFewUlps * kPolySupP;
  EXPECT_NEAR(th, 50.0, tol);
  // 5 m south of the second (east-bound, x = 100) leg, its starboard side: nearest is (100, 60);
  // theta is the first leg shortened by its fillet, the fillet, and 60 - cut along the second leg
  const double cut = kCornerRadius;  // R tan(45 deg)
  const double expected = (100.0 - cut) + kPi / 2 * kCornerRadius + (60.0 - cut);
  EXPECT_NEAR(initial_theta(path, 95.0, 60.0), expected, tol);
}

// ------------------------------------------------------------------------------ path frame

namespace {
std::vector<std::pair<const char*, Path>> frame_paths() {
  return {{"straight", StraightLine{5.0, 5.0, 2.5}},
          {"sine", SineCurve{20.0, 20.0, 0.0, 0.0}},
          {"circle cw", CirclePath{0.0, 0.0, 40.0, 1.0, true}},
          {"circle ccw", CirclePath{0.0, 0.0, 40.0, 1.0, false}},
          {"polyline", PolylinePath(kWaypoints, kCornerRadius)}};
}
}  // namespace

TEST(PathFrameEq10, OffsetAlongNormalGivesSignedCrossTrackError) {
  std::mt19937_64 rng(kSeed + 7);
  std::uniform_real_distribution<double> th(-20.0, 300.0), off(-30.0, 30.0);
  for (const auto& [name, path] : frame_paths()) {
    SCOPED_TRACE(name);
    for (int i = 0; i < kRandomCases; ++i) {
      const double t = th(rng), d = off(rng), a = off(rng);
      const PathPoint p = evaluate(path, t);
      const double sp = norm(tangent(p));
      const Vec2 T{p.dx / sp, p.dy / sp};
      const Vec2 right{-T.y, T.x};  // tangent turned +90 deg: starboard of the path in NED
      const double tol = kFewUlps * (std::abs(p.x) + std::abs(p.y) + std::abs(a) + std::abs(d));
      // pure normal offset: x_e = 0, y_e = +d on the right, -d on the left
      PathFrame f = path_frame(path, t, p.x + d * right.x, p.y + d * right.y);
      EXPECT_NEAR(f.x_e, 0.0, tol);
      EXPECT_NEAR(f.y_e, d, tol);
      f = path_frame(path, t, p.x - d * right.x, p.y - d * right.y);
      EXPECT_NEAR(f.x_e, 0.0, tol);
      EXPECT_NEAR(f.y_e, -d, tol);
      // general offset a along, d across
      f = path_frame(path, t, p.x + a * T.x + d * right.x, p.y + a * T.y + d * right.y);
      EXPECT_NEAR(f.x_e, a, tol);
      EXPECT_NEAR(f.y_e, d, tol);
      // eq. (10) literally
      const double g = f.gamma_p, dx = a * T.x + d * right.x, dy = a * T.y + d * right.y;
      EXPECT_NEAR(f.y_e, -dx * std::sin(g) + dy * std::cos(g), tol);
      EXPECT_NEAR(f.x_e, dx * std::cos(g) + dy * std::sin(g), tol);
      EXPECT_NEAR(f.path_speed, sp, kFewUlps * sp);
      EXPECT_NEAR(wrap_to_pi(f.gamma_p - std::atan2(p.dy, p.dx)), 0.0, kFewUlps);  // eq. (9)
    }
  }
  // NED sense: a north-bound line, vessel 5 m east = starboard side: y_e = +5; 3 m ahead: x_e = 3
  const PathFrame f = path_frame(StraightLine{0, 0, 0}, 0.0, 3.0, 5.0);
  EXPECT_DOUBLE_EQ(f.y_e, 5.0);
  EXPECT_DOUBLE_EQ(f.x_e, 3.0);
  // an east-bound line, vessel 2 m north of it = port side: y_e = -2
  EXPECT_NEAR(path_frame(StraightLine{0, 0, kPi / 2}, 0.0, 2.0, 0.0).y_e, -2.0, kFewUlps * 2.0);
}

TEST(PathFrameEq9, DgammaDthetaEqualsNumericalDerivativeOfGammaP) {
  // For the sine curve, gamma_p(theta) = G(s) with s = theta/lambda, gamma_p' = k sin s /
  // (lambda (1 + (1 + k cos s)^2)), k = A/lambda. |gamma_p'''| = |G''(s)| / lambda^3 with
  // G(s) = k sin s / (1 + (1 + k cos s)^2); for k = 1 a dense sample gives max |G''| < 1.2, so
  // 2 / lambda^3 bounds gamma_p'''. The circle's gamma_p is linear, the polyline's piecewise so.
  constexpr double A = 20.0, lambda = 20.0, k = A / lambda;
  const auto G = [&](double s) { return k * std::sin(s) / (1.0 + square(1.0 + k * std::cos(s))); };
  double max_G2 = 0.0;
  for (double s = 0.0; s < kTwoPi; s += 1e-3)
    max_G2 = std::max(max_G2, std::abs((G(s + 1e-3) - 2 * G(s) + G(s - 1e-3)) / 1e-6));
  const double sup_gamma3 = 2.0 * max_G2 / std::pow(lambda, 3);
  const double h = 1e-4;
  std::mt19937_64 rng(kSeed + 8);
  std::uniform_real_distribution<double> th(-20.0, 300.0);
  const ReferencePolyline ref(kWaypoints, kCornerRadius);
  for (const auto& [name, path] : frame_paths()) {
    SCOPED_TRACE(name);
    const bool is_sine = std::holds_alternative<SineCurve>(path);
    const bool is_poly = std::holds_alternative<PolylinePath>(path);
    for (int i = 0; i < kRandomCases; ++i) {
      const double t = th(rng);
      if (is_poly && std::any_of(ref.junctions.begin(), ref.junctions.end(),
                                 [&](double s) { return std::abs(t - s) < 2 * h; }))
        continue;  // gamma_p' jumps at a junction
      const PathFrame f = path_frame(path, t, 0.0, 0.0);
      const double gp = path_frame(path, t + h, 0.0, 0.0).gamma_p;
      const double gm = path_frame(path, t - h, 0.0, 0.0).gamma_p;
      const double numeric = wrap_to_pi(gp - gm) / (2.0 * h);
      // gamma from atan2 carries a few ulps of pi; rounding of t +- h as in
      // central_difference_tol; the analytic value a few ulps of |gamma'| <= 1 / R_min.
      const double tol =
          central_difference_tol(h, t, is_sine ? sup_gamma3 : 0.0, kPi, std::abs(f.dgamma_dtheta)) +
          kFewUlps / kCornerRadius;
      EXPECT_NEAR(f.dgamma_dtheta, numeric, tol);
      if (is_sine) {
        const double s = t / lambda;
        EXPECT_NEAR(f.dgamma_dtheta, G(s) / lambda, kFewUlps);
      }
    }
  }
  // a circle: gamma_p' = +-1/R exactly (clockwise positive)
  EXPECT_NEAR(path_frame(CirclePath{0, 0, 40.0, 1.0, true}, 3.0, 0, 0).dgamma_dtheta, 1.0 / 40.0,
              kFewUlps / 40.0);
  EXPECT_NEAR(path_frame(CirclePath{0, 0, 40.0, 1.0, false}, 3.0, 0, 0).dgamma_dtheta, -1.0 / 40.0,
              kFewUlps / 40.0);
}
