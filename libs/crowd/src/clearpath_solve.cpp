// ClearPath's search for the closest allowed velocity (Guy et al. 2009,
// §3.5, steps 1–5), along the boundary lines of the pieces: the scalar
// instantiation of the kernel in clearpath_lanes.hpp.

#include "clearpath_detail.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace throng::crowd::clearpath {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kNoLine = std::numeric_limits<std::size_t>::max();

// A boundary line and its distance from the target (no point on it is closer).
struct LineRef {
  double bound;
  int index;  // piece·3 + plane
};

// The pieces' lines in index order; the position of the nearest (NaN
// bounds last, ties to the lower index), kNoLine when there are none.
std::size_t boundary_lines(std::span<const Piece> pieces, const Vec2& target, std::vector<LineRef>& lines) {
  lines.clear();
  for (int i = 0; i < static_cast<int>(pieces.size()); ++i)
    for (int k = 0; k < pieces[static_cast<std::size_t>(i)].count; ++k) {
      const HalfPlane& h = pieces[static_cast<std::size_t>(i)].planes[static_cast<std::size_t>(k)];
      lines.push_back({std::abs((target - h.point).dot(h.normal)), 3 * i + k});
    }
  const auto key = [](const LineRef& r) { return std::isnan(r.bound) ? kInf : r.bound; };
  std::size_t nearest = kNoLine;
  for (std::size_t s = 0; s < lines.size(); ++s)
    if (nearest == kNoLine || key(lines[s]) < key(lines[nearest])) nearest = s;
  return nearest;
}

// One agent's pieces as the kernel's source of one lane (clearpath_lanes.hpp).
struct PiecesSource {
  using D = double;
  std::span<const Piece> pieces_;
  const std::vector<LineRef>& lines_;  // index order
  std::size_t nearest_;                // visited first
  const VelocityLimits& limits_;
  const Vec2& target_;
  double* cut_lo_;
  double* cut_hi_;

  int pieces() const { return static_cast<int>(pieces_.size()); }
  int planes(int j) const { return pieces_[static_cast<std::size_t>(j)].count; }
  PlaneOf<double> plane(int j, int k) const {
    const HalfPlane& h = pieces_[static_cast<std::size_t>(j)].planes[static_cast<std::size_t>(k)];
    return {h.point.x(), h.point.y(), h.normal.x(), h.normal.y()};
  }
  int steps() const { return 1 + static_cast<int>(lines_.size()); }
  double bound(int step) const {
    if (step == 0) return nearest_ == kNoLine ? kNaN : lines_[nearest_].bound;
    const auto s = static_cast<std::size_t>(step - 1);
    return s == nearest_ ? kNaN : lines_[s].bound;  // the nearest went first
  }
  LineOf<double> line(int step) const {
    const int index = lines_[step == 0 ? nearest_ : static_cast<std::size_t>(step - 1)].index;
    return {plane(index / 3, index % 3), static_cast<double>(index / 3), static_cast<double>(index)};
  }
  double target_x() const { return target_.x(); }
  double target_y() const { return target_.y(); }
  double max_speed() const { return limits_.max_speed; }
  double current_x() const { return limits_.current.x(); }
  double current_y() const { return limits_.current.y(); }
  double max_change() const { return limits_.max_change; }
  bool limit_change() const { return limits_.limit_change; }
  double* cut_lo() const { return cut_lo_; }
  double* cut_hi() const { return cut_hi_; }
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

bool forbidden(std::span<const Piece> pieces, const Vec2& v) {
  return std::any_of(pieces.begin(), pieces.end(), [&](const Piece& p) { return p.contains(v); });
}

std::optional<Vec2> closest_allowed(std::span<const Piece> pieces, const VelocityLimits& limits, const Vec2& target) {
  thread_local std::vector<LineRef> lines;
  thread_local std::vector<double> cuts;
  const Vec2 start = clamp_to_limits(target, limits);
  if (!forbidden(pieces, start)) return start;

  // Lemma 1: the answer lies on a boundary line.
  cuts.resize(2 * pieces.size());
  const std::size_t nearest = boundary_lines(pieces, target, lines);
  PiecesSource source{pieces, lines, nearest, limits, target, cuts.data(), cuts.data() + pieces.size()};
  Vec2 v;
  if (search_lines(source, v.x(), v.y())) return v;
  return std::nullopt;
}

}  // namespace throng::crowd::clearpath
