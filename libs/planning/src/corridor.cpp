#include "throng/planning/corridor.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <span>

namespace throng::planning {

namespace {

// ---------------------------------------------------------------------------
// Orientation of the portals.

Vec2 cell_centroid(const navmesh::CellMesh& mesh, std::uint32_t cell) {
  Vec2 sum = Vec2::Zero();
  const auto& loop = mesh.cells[cell].vertices;
  for (std::uint32_t v : loop) sum += mesh.vertices[v];
  return loop.empty() ? sum : Vec2(sum / static_cast<double>(loop.size()));
}

// cells[0] has a -> b counter-clockwise, so its interior lies left of a -> b:
// a walker leaving cells[0] faces the right of a -> b and has b on its left.
CorridorPortal orient(const navmesh::CellMesh& mesh, std::uint32_t portal, std::uint32_t from_cell) {
  const navmesh::Portal& p = mesh.portals[portal];
  const Vec2 a = mesh.vertices[p.a], b = mesh.vertices[p.b];
  if (p.cells[1] == from_cell && p.cells[0] != from_cell) return {a, b, portal};
  return {b, a, portal};
}

// Both ends of the cell's wall edges, each once.
std::vector<Vec2> wall_corners(const navmesh::CellMesh& mesh, std::uint32_t cell) {
  std::vector<Vec2> corners;
  const navmesh::ConvexCell& c = mesh.cells[cell];
  auto add = [&](std::uint32_t v) {
    const Vec2& p = mesh.vertices[v];
    if (std::find(corners.begin(), corners.end(), p) == corners.end()) corners.push_back(p);
  };
  for (std::size_t i = 0, n = c.vertices.size(); i < n; ++i) {
    if (c.edge_portal[i] != navmesh::CellMesh::kNoPortal) continue;
    add(c.vertices[i]), add(c.vertices[(i + 1) % n]);
  }
  return corners;
}

// ---------------------------------------------------------------------------
// Portals shrunk by the radius (Detour's and L&D's clearance convention).

struct ShrunkPortal {
  Vec2 left, right;
  bool narrow = false;  // narrower than 2·radius: collapsed to its middle
};

ShrunkPortal shrink(const CorridorPortal& p, double radius) {
  const Vec2 across = p.right - p.left;
  const double width = across.norm();
  if (width <= 2 * radius) {
    const Vec2 middle = (p.left + p.right) / 2;
    return {middle, middle, true};
  }
  const Vec2 step = across * (radius / width);
  return {p.left + step, p.right - step, false};
}

// ---------------------------------------------------------------------------
// Simple stupid funnel (Mononen) over shrunk portals: the turning points of
// the shortest path, as (portal, side). This is the point-agent answer; the
// discs below turn it into a path that keeps the radius around each corner.

enum class Side { left = 1, right = -1 };

struct FunnelTurn {
  std::size_t portal;
  Side side;
};

// > 0 when p is counter-clockwise (left) of the ray apex -> q.
double side_of(const Vec2& apex, const Vec2& q, const Vec2& p) { return cross(q - apex, p - apex); }

std::vector<FunnelTurn> funnel_turns(const Vec2& start, const Vec2& goal, std::span<const ShrunkPortal> portals) {
  std::vector<FunnelTurn> turns;
  const std::size_t n = portals.size();
  auto left_at = [&](std::size_t i) { return i < n ? portals[i].left : goal; };
  auto right_at = [&](std::size_t i) { return i < n ? portals[i].right : goal; };
  Vec2 apex = start, left = start, right = start;
  std::size_t left_index = 0, right_index = 0;
  bool fresh = true;  // the funnel is collapsed on its apex
  for (std::size_t i = 0; i <= n; ++i) {
    const Vec2 l = left_at(i), r = right_at(i);
    if (fresh) {
      left = l, right = r, left_index = right_index = i, fresh = false;
      continue;
    }
    if (side_of(apex, right, r) >= 0) {  // r tightens the right side
      if (apex == right || side_of(apex, left, r) < 0) {
        right = r, right_index = i;
      } else {  // right crosses over left: the left end is a corner
        turns.push_back({left_index, Side::left});
        apex = left, i = left_index, fresh = true;
        continue;
      }
    }
    if (side_of(apex, left, l) <= 0) {  // l tightens the left side
      if (apex == left || side_of(apex, right, l) > 0) {
        left = l, left_index = i;
      } else {
        turns.push_back({right_index, Side::right});
        apex = right, i = right_index, fresh = true;
        continue;
      }
    }
  }
  // The goal stands for portal n and may be recorded as a turn: not a corner.
  std::erase_if(turns, [n](const FunnelTurn& t) { return t.portal >= n; });
  return turns;
}

// ---------------------------------------------------------------------------
// The path of a disc: tangents between discs of radius `radius` around the
// corners it turns at. A corner on the walker's left is passed on its right,
// turning counter-clockwise around it. Between the first and the last cell
// the portal ends are enough: cells are convex, so a cell's boundary between
// two consecutive portal ends bulges outwards and the portal ends are the
// only corners the path can bend around. In the start and goal cells a wall
// need not end at a portal of the corridor (it meets a portal at an acute
// angle, or ends at a side portal): their wall corners are candidates too,
// for the legs in those cells. That is enough for straight legs: one whose
// own ends are the radius from the walls and that keeps the radius from both
// ends of a wall keeps it from the whole wall (the nearest points of two
// segments that do not cross include an end of one of them).

struct Disc {
  Vec2 centre;
  Side side = Side::left;
  double signed_radius = 0;  // +r left corner, -r right corner, 0 a point the path must pass
  long first = 0, last = 0;  // the portals (indices into the corridor) whose end it is
                             // (-1 / n: a corner of the start / goal cell)
  bool pinned = false;       // start, goal, middle of a narrow portal: never removed
};

double sign_of(Side side) { return side == Side::left ? 1.0 : -1.0; }

Disc corner_disc(const CorridorPortal& p, std::size_t index, Side side, double radius) {
  const auto j = static_cast<long>(index);
  return {side == Side::left ? p.left : p.right, side, sign_of(side) * radius, j, j, false};
}

Disc pinned_disc(const Vec2& at, long index) { return {at, Side::left, 0, index, index, true}; }

struct Leg {
  Vec2 from, to;
};

// Tangent from disc a to disc b. With D = b - a and Δ = ρb - ρa the
// tangent direction d satisfies D = L·d + Δ·perp(d), and the tangent point
// of a disc is centre - ρ·perp(d).
Leg tangent(const Disc& a, const Disc& b) {
  const Vec2 d_ab = b.centre - a.centre;
  const double distance2 = d_ab.squaredNorm();
  const double delta = b.signed_radius - a.signed_radius;
  const double length2 = distance2 - delta * delta;
  if (length2 <= 1e-14) {
    // Discs overlap on opposite sides (a gap narrower than 2·radius) or the
    // start lies inside a corner's disc: pass between the centres.
    const double ra = std::abs(a.signed_radius), rb = std::abs(b.signed_radius);
    const double t = ra + rb > 0 ? ra / (ra + rb) : 0.5;
    const Vec2 between = a.centre + t * d_ab;
    return {between, between};
  }
  const double distance = std::sqrt(distance2), length = std::sqrt(length2);
  const Vec2 unit = d_ab / distance;
  const Vec2 direction = (length * unit - delta * perp(unit)) / distance;
  return {a.centre - a.signed_radius * perp(direction), b.centre - b.signed_radius * perp(direction)};
}

std::vector<Leg> legs_of(const std::vector<Disc>& discs) {
  std::vector<Leg> legs;
  for (std::size_t k = 0; k + 1 < discs.size(); ++k) legs.push_back(tangent(discs[k], discs[k + 1]));
  return legs;
}

// A corner the path does not turn around the right way (it would wrap
// a left corner clockwise) is not needed: the string slips off it.
std::optional<std::size_t> wrong_turn(const std::vector<Disc>& discs, const std::vector<Leg>& legs) {
  std::optional<std::size_t> worst;
  double worst_value = 0;
  for (std::size_t k = 1; k + 1 < discs.size(); ++k) {
    if (discs[k].pinned) continue;
    const Vec2 in = legs[k - 1].to - legs[k - 1].from, out = legs[k].to - legs[k].from;
    const double scale = in.norm() * out.norm();
    if (scale <= 0) continue;
    const double turn = sign_of(discs[k].side) * cross(in, out) / scale;
    if (turn < -1e-9 && turn < worst_value) worst_value = turn, worst = k;
  }
  return worst;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// How far corner q (with side sign) intrudes into the leg's clearance; <= 0
// when it does not. A corner on the wrong side of the leg, level with it,
// means the leg leaves the corridor: an intrusion deeper than the radius.
double intrusion(const Leg& leg, const Vec2& q, double sign, double radius) {
  const Vec2 d = leg.to - leg.from;
  const double len = d.norm();
  if (len <= 1e-12) return radius - (q - leg.from).norm();
  const double side = sign * cross(d, q - leg.from) / len;
  const double t = (q - leg.from).dot(d) / (len * len);
  if (side < 0 && t >= 0 && t <= 1) return radius - side;
  return radius - distance_to_segment(q, leg.from, leg.to);
}

struct Intruder {
  std::size_t leg;
  Disc disc;
};

bool same_corner(const Disc& a, const Disc& b) { return a.centre == b.centre && a.side == b.side; }

// The deepest intrusion of a portal end into a leg, among the portals the
// leg spans (a corner of a far part of the corridor seen through a thin wall
// is not this leg's business), or of a start (goal) cell corner into a leg
// that starts (ends) in that cell. A cell corner is on the side of the leg
// it lies on: the leg runs inside the convex cell, so the wall at the corner
// lies on that side too.
std::optional<Intruder> deepest_intruder(const std::vector<Disc>& discs, const std::vector<Leg>& legs,
                                         const Corridor& corridor, std::span<const ShrunkPortal> shrunk,
                                         double radius) {
  std::optional<Intruder> best;
  double best_depth = 1e-7;
  const std::span<const CorridorPortal> portals = corridor.portals;
  const long n = static_cast<long>(portals.size());
  auto cell_corners = [&](std::size_t k, const std::vector<Vec2>& corners, long index) {
    const Leg& leg = legs[k];
    for (const Vec2& q : corners) {
      // The start or goal itself within the radius: no path keeps it.
      if ((q - corridor.start).norm() < radius || (q - corridor.goal).norm() < radius) continue;
      const Side side = cross(leg.to - leg.from, q - leg.from) >= 0 ? Side::left : Side::right;
      const double depth = intrusion(leg, q, sign_of(side), radius);
      if (depth <= best_depth) continue;
      if (std::any_of(discs.begin(), discs.end(), [&](const Disc& d) { return d.centre == q; })) continue;
      best_depth = depth, best = Intruder{k, {q, side, sign_of(side) * radius, index, index, false}};
    }
  };
  for (std::size_t k = 0; k < legs.size(); ++k) {
    if (discs[k].first < 0) cell_corners(k, corridor.start_corners, -1);
    if (discs[k + 1].last >= n) cell_corners(k, corridor.goal_corners, n);
    const long lo = std::max(0L, discs[k].first), hi = std::min(n - 1, discs[k + 1].last);
    for (long j = lo; j <= hi; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (shrunk[ju].narrow) continue;  // passed at its middle, clearance impossible
      for (const Side side : {Side::left, Side::right}) {
        const Disc candidate = corner_disc(portals[ju], ju, side, radius);
        const double depth = intrusion(legs[k], candidate.centre, sign_of(side), radius);
        if (depth <= best_depth) continue;
        if (std::any_of(discs.begin(), discs.end(), [&](const Disc& d) { return same_corner(d, candidate); })) continue;
        best_depth = depth, best = Intruder{k, candidate};
      }
    }
  }
  return best;
}

// Consecutive portals sharing an end are one corner: widen its range.
void extend_corner_ranges(std::vector<Disc>& discs, std::span<const CorridorPortal> portals) {
  const long n = static_cast<long>(portals.size());
  for (Disc& d : discs) {
    if (d.pinned) continue;
    auto end_of = [&](long j) {
      const auto& p = portals[static_cast<std::size_t>(j)];
      return d.side == Side::left ? p.left : p.right;
    };
    while (d.first > 0 && end_of(d.first - 1) == d.centre) --d.first;
    while (d.last + 1 < n && end_of(d.last + 1) == d.centre) ++d.last;
  }
}

// Start, corners from the funnel, middles of narrow portals, goal.
std::vector<Disc> initial_discs(const Corridor& corridor, std::span<const ShrunkPortal> shrunk, double radius) {
  const long n = static_cast<long>(shrunk.size());
  std::vector<Disc> discs{pinned_disc(corridor.start, -1)};
  Vec2 piece_start = corridor.start;
  std::size_t piece_first = 0;
  for (std::size_t i = 0; i <= shrunk.size(); ++i) {
    if (i < shrunk.size() && !shrunk[i].narrow) continue;
    const Vec2 piece_end = i < shrunk.size() ? shrunk[i].left : corridor.goal;
    const auto piece = shrunk.subspan(piece_first, i - piece_first);
    for (const FunnelTurn& t : funnel_turns(piece_start, piece_end, piece)) {
      const std::size_t j = piece_first + t.portal;
      const Disc d = corner_disc(corridor.portals[j], j, t.side, radius);
      if (!same_corner(d, discs.back())) discs.push_back(d);
    }
    if (i < shrunk.size()) discs.push_back(pinned_disc(piece_end, static_cast<long>(i)));
    piece_start = piece_end, piece_first = i + 1;
  }
  discs.push_back(pinned_disc(corridor.goal, n));
  return discs;
}

// Remove corners the path slips off and add portal ends that intrude, until
// neither happens (bounded: each step changes one corner).
std::vector<Disc> settle_discs(const Corridor& corridor, std::span<const ShrunkPortal> shrunk, double radius) {
  std::vector<Disc> discs = initial_discs(corridor, shrunk, radius);
  extend_corner_ranges(discs, corridor.portals);
  const std::size_t budget =
      4 * (corridor.portals.size() + corridor.start_corners.size() + corridor.goal_corners.size()) + 16;
  for (std::size_t step = 0; step < budget; ++step) {
    const std::vector<Leg> legs = legs_of(discs);
    if (const auto k = wrong_turn(discs, legs)) {
      discs.erase(discs.begin() + static_cast<std::ptrdiff_t>(*k));
      continue;
    }
    const auto intruder = deepest_intruder(discs, legs, corridor, shrunk, radius);
    if (!intruder) break;
    discs.insert(discs.begin() + static_cast<std::ptrdiff_t>(intruder->leg + 1), intruder->disc);
    extend_corner_ranges(discs, corridor.portals);
  }
  return discs;
}

// The arc around a corner from where the path arrives to where it leaves,
// as a polygon circumscribed about the disc: every chord stays tangent to
// or outside the disc, so sampling never cuts the corner.
void append_arc(const Disc& disc, const Vec2& arrive, const Vec2& depart, std::vector<Vec2>& out) {
  out.push_back(arrive);
  const double sign = sign_of(disc.side);
  const Vec2 a = arrive - disc.centre, b = depart - disc.centre;
  double sweep = sign * std::atan2(cross(a, b), a.dot(b));
  if (sweep < 0) sweep += 2 * std::numbers::pi;
  if (sweep > 2 * std::numbers::pi - 1e-9) sweep = 0;
  constexpr double max_step = std::numbers::pi / 18;  // 10°: vertices 0.4 % outside the disc
  const auto steps = static_cast<int>(std::ceil(sweep / max_step));
  if (steps > 0 && a.norm() > 0) {
    const double step = sweep / steps, start = std::atan2(a.y(), a.x());
    const double ra = a.norm(), rb = b.norm();
    for (int s = 0; s < steps; ++s) {
      const double f = (s + 0.5) / steps, angle = start + sign * (s + 0.5) * step;
      const double r = ((1 - f) * ra + f * rb) / std::cos(step / 2);
      out.push_back(disc.centre + r * Vec2(std::cos(angle), std::sin(angle)));
    }
  }
  out.push_back(depart);
}

std::vector<Vec2> polyline_of(const std::vector<Disc>& discs) {
  const std::vector<Leg> legs = legs_of(discs);
  std::vector<Vec2> raw{discs.front().centre};
  for (std::size_t k = 1; k + 1 < discs.size(); ++k) append_arc(discs[k], legs[k - 1].to, legs[k].from, raw);
  std::vector<Vec2> out{raw.front()};
  for (std::size_t i = 1; i < raw.size(); ++i)
    if ((raw[i] - out.back()).squaredNorm() > 1e-18) out.push_back(raw[i]);
  out.push_back(discs.back().centre);
  if (out.size() > 2 && (out[out.size() - 2] - out.back()).squaredNorm() <= 1e-18) out.erase(out.end() - 2);
  return out;
}

// ---------------------------------------------------------------------------
// Visibility cones (L&D 2004 §4.2, figure 9), as unit directions from the
// agent; each cone is narrower than a half-turn.

struct Cone {
  Vec2 left, right;
};

bool cone_contains(const Cone& c, const Vec2& d) { return cross(c.right, d) >= 0 && cross(d, c.left) >= 0; }

double cone_angle(const Cone& c) { return std::atan2(cross(c.right, c.left), c.right.dot(c.left)); }

// The cone from `position` through the shrunk portal; none when the agent is
// on or past the portal's line (it sees the portal from behind).
std::optional<Cone> cone_to(const Vec2& position, const ShrunkPortal& p, const CorridorPortal& full) {
  if (cross(full.right - position, full.left - position) <= 1e-12) return std::nullopt;
  const Vec2 l = p.left - position, r = p.right - position;
  if (l.norm() <= 1e-12 || r.norm() <= 1e-12) return std::nullopt;
  return Cone{l.normalized(), r.normalized()};
}

std::optional<Cone> intersect(const Cone& a, const Cone& b) {
  const Cone c{cross(a.left, b.left) < 0 ? b.left : a.left, cross(a.right, b.right) > 0 ? b.right : a.right};
  // The side tests are only meaningful for overlapping cones: check that the
  // new sides lie in both, which rules out cones pointing apart.
  const bool sides_inside =
      cone_contains(a, c.left) && cone_contains(b, c.left) && cone_contains(a, c.right) && cone_contains(b, c.right);
  if (!sides_inside || cross(c.right, c.left) < 0) return std::nullopt;
  return c;
}

Vec2 bisector(const Cone& c) {
  const Vec2 sum = c.left + c.right;
  return sum.norm() > 1e-12 ? Vec2(sum.normalized()) : Vec2(-perp(c.left));
}

// Inside the cone: the goal itself; outside: the cone side nearest to it.
Vec2 towards_goal(const Cone& c, const Vec2& to_goal) {
  const Vec2 g = to_goal.normalized();
  if (cone_contains(c, g)) return g;
  return g.dot(c.left) >= g.dot(c.right) ? c.left : c.right;
}

}  // namespace

Corridor make_corridor(const navmesh::NavMesh& navmesh, const PathResult& path) {
  const navmesh::CellMesh& mesh = navmesh.cells;
  Corridor corridor;
  if (!path.waypoints.empty()) {
    corridor.start = path.waypoints.front(), corridor.goal = path.waypoints.back();
  } else if (!path.cells.empty()) {
    corridor.start = cell_centroid(mesh, path.cells.front()), corridor.goal = cell_centroid(mesh, path.cells.back());
  }
  for (std::size_t i = 0; i < path.portals.size() && i < path.cells.size(); ++i)
    corridor.portals.push_back(orient(mesh, path.portals[i], path.cells[i]));
  if (!path.cells.empty()) {
    corridor.start_corners = wall_corners(mesh, path.cells.front());
    corridor.goal_corners = wall_corners(mesh, path.cells.back());
  }
  return corridor;
}

std::vector<Vec2> string_pull(const Corridor& corridor, double radius) {
  std::vector<ShrunkPortal> shrunk;
  shrunk.reserve(corridor.portals.size());
  for (const CorridorPortal& p : corridor.portals) shrunk.push_back(shrink(p, radius));
  return polyline_of(settle_discs(corridor, shrunk, radius));
}

double polyline_length(const std::vector<Vec2>& points) {
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

VisualDirection visual_direction(const Corridor& corridor, std::size_t first_portal, const Vec2& position,
                                 double radius, double min_angle_rad) {
  const Vec2 to_goal = corridor.goal - position;
  const auto& portals = corridor.portals;
  // Portals seen from behind are already crossed (the agent is past them).
  std::optional<Cone> cone;
  std::size_t i = first_portal;
  for (; i < portals.size() && !cone; ++i) cone = cone_to(position, shrink(portals[i], radius), portals[i]);
  if (!cone) {
    if (to_goal.norm() <= 1e-9) return {};
    return {to_goal.normalized(), 0};
  }
  // L&D §4.2: intersect the cones in order; the first one is always taken,
  // since the agent has to pass that portal whatever its width.
  std::size_t seen = 1;
  for (; i < portals.size(); ++i) {
    const auto next = cone_to(position, shrink(portals[i], radius), portals[i]);
    const auto narrowed = next ? intersect(*cone, *next) : std::nullopt;
    if (!narrowed || cone_angle(*narrowed) < min_angle_rad) return {bisector(*cone), seen};
    cone = narrowed, ++seen;
  }
  if (to_goal.norm() <= 1e-9) return {bisector(*cone), seen};
  return {towards_goal(*cone, to_goal), seen};
}

}  // namespace throng::planning
