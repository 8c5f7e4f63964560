// ClearPath's search for the closest allowed velocity (Guy et al. 2009,
// §3.5, steps 1–5), along the boundary lines of the pieces.

#include "clearpath_detail.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace throng::crowd::clearpath {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Interval {
  double lo, hi;
};

// Parameters t of the line point + t·dir inside the disc (centre, radius).
Interval chord(const Vec2& point, const Vec2& dir, const Vec2& centre, double radius) {
  const Vec2 rel = point - centre;
  const double b = rel.dot(dir);
  const double disc = b * b - rel.squaredNorm() + radius * radius;
  if (disc < 0) return {kInf, -kInf};
  const double h = std::sqrt(disc);
  return {-b - h, -b + h};
}

// The open interval of t for which point + t·dir lies inside the piece
// (empty when lo >= hi). A convex piece meets a line in one interval.
Interval clip(const Piece& piece, const Vec2& point, const Vec2& dir) {
  Interval in{-kInf, kInf};
  for (int k = 0; k < piece.count; ++k) {
    const HalfPlane& h = piece.planes[k];
    const double a = (point - h.point).dot(h.normal);
    const double b = dir.dot(h.normal);
    if (std::abs(b) < kParallel) {
      if (a <= 0) return {kInf, -kInf};  // the whole line is on the allowed side
      continue;
    }
    const double t = -a / b;
    if (b > 0)
      in.lo = std::max(in.lo, t);
    else
      in.hi = std::min(in.hi, t);
    if (in.lo >= in.hi) return in;
  }
  return in;
}

struct LineRef {
  double bound;  // distance from the target to the line: no point on it is closer
  int piece, plane;
};

}  // namespace

Vec2 clamp_to_limits(const Vec2& target, const VelocityLimits& limits) {
  const double vmax = limits.max_speed;
  const bool in_speed = target.norm() <= vmax;
  const bool in_change = !limits.limit_change || (target - limits.current).norm() <= limits.max_change;
  if (in_speed && in_change) return target;
  const auto onto_speed = [&](const Vec2& v) {
    const double n = v.norm();
    return n > vmax ? Vec2(v * (vmax / n)) : v;
  };
  if (!limits.limit_change) return onto_speed(target);

  // Closest point of the lens |v| ≤ vmax ∩ |v − c| ≤ a·dt: on one circle
  // inside the other disc, or at a corner where the circles cross.
  const Vec2 c = limits.current;
  const double a = limits.max_change;
  Vec2 best = onto_speed(target);
  double best_d = kInf;
  const auto consider = [&](const Vec2& v) {
    if (v.norm() > vmax * (1 + 1e-12) + 1e-12 || (v - c).norm() > a * (1 + 1e-12) + 1e-12) return;
    const double dist = (v - target).norm();
    if (dist < best_d) best_d = dist, best = v;
  };
  consider(onto_speed(target));
  const Vec2 dc = target - c;
  const double ndc = dc.norm();
  if (ndc > 0) consider(c + dc * (std::min(a, ndc) / ndc));
  const double dcn = c.norm();
  if (dcn > 0) {
    // Circle–circle intersection: along c at x, offset ±y.
    const double x = (dcn * dcn + vmax * vmax - a * a) / (2 * dcn);
    const double y2 = vmax * vmax - x * x;
    if (y2 >= 0) {
      const Vec2 e = c / dcn;
      const double y = std::sqrt(y2);
      consider(e * x + perp(e) * y);
      consider(e * x - perp(e) * y);
    }
  }
  return best;
}

std::optional<Vec2> closest_allowed(std::span<const Piece> pieces, const VelocityLimits& limits, const Vec2& target) {
  const auto allowed = [&](const Vec2& v) {
    return std::none_of(pieces.begin(), pieces.end(), [&](const Piece& p) { return p.contains(v); });
  };
  const Vec2 start = clamp_to_limits(target, limits);
  if (allowed(start)) return start;

  // Lemma 1: the answer lies on a boundary line. Visit the lines nearest the
  // target first; a line farther than the best point found cannot improve it.
  thread_local std::vector<LineRef> lines;
  thread_local std::vector<Interval> cuts;
  lines.clear();
  for (int i = 0; i < static_cast<int>(pieces.size()); ++i)
    for (int k = 0; k < pieces[i].count; ++k) {
      const HalfPlane& h = pieces[i].planes[k];
      lines.push_back({std::abs((target - h.point).dot(h.normal)), i, k});
    }
  std::sort(lines.begin(), lines.end(), [](const LineRef& x, const LineRef& y) {
    return x.bound < y.bound || (x.bound == y.bound && (x.piece < y.piece || (x.piece == y.piece && x.plane < y.plane)));
  });

  std::optional<Vec2> best;
  double best_d2 = kInf;
  for (const LineRef& line : lines) {
    if (line.bound * line.bound >= best_d2) break;
    const HalfPlane& h = pieces[line.piece].planes[line.plane];
    const Vec2 dir{-h.normal.y(), h.normal.x()};
    Interval reach = chord(h.point, dir, Vec2::Zero(), limits.max_speed);
    if (limits.limit_change) {
      const Interval change = chord(h.point, dir, limits.current, limits.max_change);
      reach = {std::max(reach.lo, change.lo), std::min(reach.hi, change.hi)};
    }
    if (!(reach.lo <= reach.hi)) continue;

    // Step 2–5: the other pieces cut open intervals out of the reachable
    // chord; a point on this line is never inside its own piece.
    cuts.clear();
    for (int j = 0; j < static_cast<int>(pieces.size()); ++j) {
      if (j == line.piece) continue;
      const Interval in = clip(pieces[j], h.point, dir);
      if (in.lo < in.hi && in.hi + kMargin > reach.lo && in.lo - kMargin < reach.hi)
        cuts.push_back({in.lo - kMargin, in.hi + kMargin});
    }
    std::sort(cuts.begin(), cuts.end(), [](const Interval& x, const Interval& y) { return x.lo < y.lo; });

    const double wanted = (target - h.point).dot(dir);
    const auto consider = [&](double lo, double hi) {
      if (lo > hi) return;
      const double t = std::clamp(wanted, lo, hi);
      const Vec2 v = h.point + t * dir;
      const double d2 = (v - target).squaredNorm();
      if (d2 < best_d2) best_d2 = d2, best = v;
    };
    double free_from = reach.lo;  // start of the current allowed stretch
    for (const Interval& cut : cuts) {
      if (cut.lo > free_from) consider(free_from, std::min(cut.lo, reach.hi));
      free_from = std::max(free_from, cut.hi);
      if (free_from > reach.hi) break;
    }
    if (free_from <= reach.hi) consider(free_from, reach.hi);
  }
  return best;
}

}  // namespace throng::crowd::clearpath
