// The city of Lamarche & Donikian (2004): about 2,600 buildings on a
// 1.3 x 1.3 km ground plane.
//
// The layout is built coarse to fine:
//  1. A street grid whose crossings are jittered and some of whose streets jog
//     sideways at every crossing; a few pairs of blocks are merged.
//  2. Diagonal avenues through the grid and plazas around some crossings are
//     cut out of the blocks.
//  3. Every block is split recursively into lots separated by alleys; some
//     lots become rows of terraced houses that touch exactly.
//  4. One building per lot: a prism over the lot set back from the street, or
//     an L, U, T or courtyard building in the largest rectangle the lot holds.
//
// Everything is made of convex polygons clipped by half-planes, which makes the
// guarantees a navigation mesh needs cheap to keep: lots are convex and either
// at least an alley apart or share an edge exactly, every footprint stays
// inside its lot and what it leaves of the lot touches the lot's border, so
// the open space is one connected region apart from closed courtyards.

#include "generators.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace throng::assetgen {

namespace {

constexpr double kCitySize = 1300.0;
constexpr double kBorder = 8.0;        // open ring along the edge of the ground
constexpr double kMaxLotArea = 480.0;  // lots are split until about this size
constexpr double kMaxCourtyardLot = 2200.0;
constexpr double kMinLotSide = 9.0;      // no cut leaves a lot thinner than this
constexpr double kMinPieceArea = 120.0;  // smaller leftovers of blocks stay open
constexpr double kMinFootprintArea = 50.0;
constexpr double kPassageWidth = 4.0;  // courtyard gateway to the street

// ---------------------------------------------------------------- 2D vectors

P2 operator+(P2 a, P2 b) { return {a.x + b.x, a.y + b.y}; }
P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
P2 operator*(P2 a, double s) { return {a.x * s, a.y * s}; }
double dot(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }
double cross(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }
double length(P2 a) { return std::hypot(a.x, a.y); }
P2 normalized(P2 a) { return a * (1.0 / length(a)); }
P2 left_normal(P2 a) { return {-a.y, a.x}; }

P2 direction_at(double degrees) {
  const double radians = degrees * std::numbers::pi / 180.0;
  return {std::cos(radians), std::sin(radians)};
}

// ------------------------------------------------------------ convex polygons

// What lies beyond an edge decides how far a building keeps from it.
enum class Edge : std::uint8_t {
  street,  // a street, avenue or plaza
  alley,   // a gap of at least 2 m to the next lot
  party,   // the next lot, whose building touches this one exactly
};

struct Polygon {
  std::vector<P2> points;   // counter-clockwise, convex
  std::vector<Edge> edges;  // edges[i] runs from points[i] to points[i + 1]

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.size() < 3; }
  P2 point(std::size_t i) const { return points[i % points.size()]; }
};

struct HalfPlane {
  P2 normal;
  double offset;  // keeps the points p with dot(normal, p) >= offset
};

double side(HalfPlane h, P2 p) { return dot(h.normal, p) - h.offset; }

void erase_vertex(Polygon& poly, std::size_t i) {
  poly.points.erase(poly.points.begin() + static_cast<std::ptrdiff_t>(i));
  poly.edges.erase(poly.edges.begin() + static_cast<std::ptrdiff_t>(i));
}

// Clipping leaves repeated and collinear vertices, which the ear clipper
// cannot triangulate.
void simplify(Polygon& poly) {
  bool changed = true;
  while (changed && poly.size() >= 3) {
    changed = false;
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n && !changed; ++i) {
      const std::size_t prev = (i + n - 1) % n;
      const P2 in = poly.points[i] - poly.points[prev], out = poly.point(i + 1) - poly.points[i];
      if (length(in) < 1e-6) {
        erase_vertex(poly, prev);  // the edge leaving i keeps its kind
        changed = true;
      } else if (std::abs(cross(in, out)) <= 1e-9 * length(in) * length(out)) {
        erase_vertex(poly, i);  // prev's edge now runs straight on
        changed = true;
      }
    }
  }
  if (poly.size() < 3) poly = {};
}

// Sutherland-Hodgman; edges along the cut line get the kind `cut`.
Polygon clip(const Polygon& poly, HalfPlane h, Edge cut) {
  Polygon out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const P2 p = poly.points[i], q = poly.point(i + 1);
    const double sp = side(h, p), sq = side(h, q);
    if (sp >= 0) {
      out.points.push_back(p);
      out.edges.push_back(poly.edges[i]);
    }
    if ((sp >= 0) != (sq >= 0)) {
      out.points.push_back(p + (q - p) * (sp / (sp - sq)));
      out.edges.push_back(sp >= 0 ? cut : poly.edges[i]);
    }
  }
  simplify(out);
  return out;
}

Polygon clip(Polygon poly, std::span<const HalfPlane> planes, Edge cut) {
  for (const HalfPlane& h : planes) poly = clip(poly, h, cut);
  return poly;
}

double area(const Polygon& poly) {
  double twice = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) twice += cross(poly.points[i], poly.point(i + 1));
  return 0.5 * twice;
}

double perimeter(const Polygon& poly) {
  double sum = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) sum += length(poly.point(i + 1) - poly.points[i]);
  return sum;
}

P2 centroid(const Polygon& poly) {
  P2 sum;
  for (const P2& p : poly.points) sum = sum + p;
  return sum * (1.0 / static_cast<double>(poly.size()));
}

// Area over perimeter is about half the width of a long thin polygon.
bool is_sturdy(const Polygon& poly, double min_area, double min_half_width) {
  return !poly.empty() && area(poly) >= min_area && area(poly) >= min_half_width * perimeter(poly);
}

Polygon rectangle(P2 lo, P2 hi, Edge kind) {
  return {{lo, {hi.x, lo.y}, hi, {lo.x, hi.y}}, {kind, kind, kind, kind}};
}

struct Extent {
  double lo, hi;
  double size() const { return hi - lo; }
};

Extent extent(const Polygon& poly, P2 axis) {
  Extent e{dot(axis, poly.points[0]), dot(axis, poly.points[0])};
  for (const P2& p : poly.points) {
    e.lo = std::min(e.lo, dot(axis, p));
    e.hi = std::max(e.hi, dot(axis, p));
  }
  return e;
}

P2 edge_direction(const Polygon& poly, std::size_t i) { return normalized(poly.point(i + 1) - poly.points[i]); }

// Index of the longest edge of the given kind, or -1 when there is none.
int longest_edge(const Polygon& poly, Edge kind) {
  int best = -1;
  double best_length = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const double l = length(poly.point(i + 1) - poly.points[i]);
    if (poly.edges[i] == kind && l > best_length) {
      best = static_cast<int>(i);
      best_length = l;
    }
  }
  return best;
}

int longest_edge(const Polygon& poly) {
  int best = 0;
  for (std::size_t i = 1; i < poly.size(); ++i)
    if (length(poly.point(i + 1) - poly.points[i]) > length(poly.point(best + 1) - poly.points[best]))
      best = static_cast<int>(i);
  return best;
}

bool has_edge(const Polygon& poly, Edge kind) {
  return std::find(poly.edges.begin(), poly.edges.end(), kind) != poly.edges.end();
}

// Moves every edge inwards by its own distance.
Polygon inset(const Polygon& poly, std::span<const double> distances) {
  Polygon out = poly;
  for (std::size_t i = 0; i < poly.size() && !out.empty(); ++i) {
    if (distances[i] <= 0) continue;  // already on the right side: clipping would only add noise
    const P2 n = left_normal(edge_direction(poly, i));
    out = clip(out, {n, dot(n, poly.points[i]) + distances[i]}, poly.edges[i]);
  }
  return out;
}

Polygon inset(const Polygon& poly, double distance) {
  const std::vector<double> distances(poly.size(), distance);
  return inset(poly, distances);
}

// Sharp corners (where avenues cut blocks) would give needle-like walls: cut
// each off where the building has become 4 m wide.
Polygon trim_sharp_corners(Polygon poly) {
  constexpr double min_cosine = 0.64;  // corners sharper than about 50 degrees
  std::vector<HalfPlane> cuts;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const P2 v = poly.points[i];
    const P2 to_prev = normalized(poly.point(i + poly.size() - 1) - v), to_next = normalized(poly.point(i + 1) - v);
    const double cosine = dot(to_prev, to_next);
    if (cosine <= min_cosine) continue;
    const P2 bisector = normalized(to_prev + to_next);
    const double depth = 2.0 / std::tan(0.5 * std::acos(std::min(cosine, 1.0)));
    cuts.push_back({bisector, dot(bisector, v) + depth});
  }
  return clip(std::move(poly), cuts, Edge::alley);
}

// --------------------------------------------------------------- street grid

struct StreetGrid {
  std::vector<double> x_widths, y_widths;  // of vertical street i, horizontal street j
  std::vector<std::vector<P2>> nodes;      // nodes[i][j]: where vertical i crosses horizontal j
  // Sideways shift of vertical street i between crossings j and j + 1
  // (x_shifts[i][j]) and of horizontal street j between crossings i and i + 1
  // (y_shifts[j][i]): staggered junctions instead of clean crossroads.
  std::vector<std::vector<double>> x_shifts, y_shifts;

  std::size_t columns() const { return x_widths.size() - 1; }
  std::size_t rows() const { return y_widths.size() - 1; }
};

// Centrelines from 0 to kCitySize, irregularly spaced.
std::vector<double> street_lines(Random& random) {
  std::vector<double> spacings;
  double total = 0;
  while (total < kCitySize - 60.0) {
    spacings.push_back(random.uniform(62.0, 118.0));
    total += spacings.back();
  }
  std::vector<double> lines{0.0};
  double at = 0;
  for (double s : spacings) {
    at += s * kCitySize / total;
    lines.push_back(at);
  }
  lines.back() = kCitySize;  // exact, whatever the rounding
  return lines;
}

// The border streets lie half off the ground, leaving `kBorder` metres on it.
std::vector<double> street_widths(std::size_t count, Random& random) {
  std::vector<double> widths(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (i == 0 || i + 1 == count)
      widths[i] = 2 * kBorder;
    else
      widths[i] = random.chance(0.25) ? random.uniform(16.0, 25.0) : random.uniform(8.0, 14.0);
  }
  return widths;
}

// Shifts for the streets of one direction: only narrow streets between wide
// enough blocks are staggered, so that no block gets too thin.
std::vector<std::vector<double>> street_shifts(const std::vector<double>& lines, const std::vector<double>& widths,
                                               std::size_t segments, Random& random) {
  std::vector<std::vector<double>> shifts(lines.size(), std::vector<double>(segments, 0.0));
  for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
    const bool roomy = lines[i] - lines[i - 1] >= 80.0 && lines[i + 1] - lines[i] >= 80.0;
    if (!roomy || widths[i] > 14.0 || !random.chance(0.35)) continue;
    for (double& s : shifts[i]) s = random.uniform(-8.0, 8.0);
  }
  return shifts;
}

StreetGrid make_street_grid(Random& random) {
  const std::vector<double> xs = street_lines(random), ys = street_lines(random);
  StreetGrid grid;
  grid.x_widths = street_widths(xs.size(), random);
  grid.y_widths = street_widths(ys.size(), random);
  grid.nodes.assign(xs.size(), std::vector<P2>(ys.size()));
  for (std::size_t i = 0; i < xs.size(); ++i)
    for (std::size_t j = 0; j < ys.size(); ++j) {
      // The border streets stay straight so the city keeps its square outline.
      const bool x_border = i == 0 || i + 1 == xs.size(), y_border = j == 0 || j + 1 == ys.size();
      grid.nodes[i][j] = {xs[i] + (x_border ? 0.0 : random.uniform(-5.0, 5.0)),
                          ys[j] + (y_border ? 0.0 : random.uniform(-5.0, 5.0))};
    }
  grid.x_shifts = street_shifts(xs, grid.x_widths, ys.size() - 1, random);
  grid.y_shifts = street_shifts(ys, grid.y_widths, xs.size() - 1, random);
  return grid;
}

// The side of line a-b where `inside` lies, at least `distance` from the line.
HalfPlane facing(P2 a, P2 b, P2 inside, double distance) {
  P2 n = left_normal(normalized(b - a));
  if (dot(n, inside - a) < 0) n = n * -1.0;
  return {n, dot(n, a) + distance};
}

struct CellSides {
  HalfPlane left, right, bottom, top;
};

CellSides cell_sides(const StreetGrid& grid, std::size_t i, std::size_t j) {
  const auto& n = grid.nodes;
  const P2 centre = (n[i][j] + n[i + 1][j] + n[i][j + 1] + n[i + 1][j + 1]) * 0.25;
  const auto vertical = [&](std::size_t k) {
    const P2 shift{grid.x_shifts[k][j], 0.0};
    return facing(n[k][j] + shift, n[k][j + 1] + shift, centre, grid.x_widths[k] / 2);
  };
  const auto horizontal = [&](std::size_t k) {
    const P2 shift{0.0, grid.y_shifts[k][i]};
    return facing(n[i][k] + shift, n[i + 1][k] + shift, centre, grid.y_widths[k] / 2);
  };
  return {vertical(i), vertical(i + 1), horizontal(j), horizontal(j + 1)};
}

enum class Merge : std::uint8_t { none, with_right, with_top, absorbed };

// A few pairs of neighbouring cells lose the narrow street between them.
std::vector<Merge> choose_merges(const StreetGrid& grid, Random& random) {
  const std::size_t columns = grid.columns(), rows = grid.rows();
  std::vector<Merge> merges(columns * rows, Merge::none);
  const int wanted = random.integer(6, 10);
  for (int attempt = 0, done = 0; attempt < 300 && done < wanted; ++attempt) {
    const auto i = static_cast<std::size_t>(random.integer(0, static_cast<int>(columns) - 1));
    const auto j = static_cast<std::size_t>(random.integer(0, static_cast<int>(rows) - 1));
    const bool right = random.chance(0.5);
    const std::size_t i2 = right ? i + 1 : i, j2 = right ? j : j + 1;
    if (i2 >= columns || j2 >= rows) continue;
    if (merges[i * rows + j] != Merge::none || merges[i2 * rows + j2] != Merge::none) continue;
    if ((right ? grid.x_widths[i + 1] : grid.y_widths[j + 1]) > 14.0) continue;  // keep main streets
    merges[i * rows + j] = right ? Merge::with_right : Merge::with_top;
    merges[i2 * rows + j2] = Merge::absorbed;
    ++done;
  }
  return merges;
}

// Each block is the intersection of the half-planes its streets leave free.
// For merged cells all the outer sides of both cells count: the result may be
// a little smaller than the two cells, never closer to a street.
std::vector<Polygon> grid_blocks(const StreetGrid& grid, Random& random) {
  const std::vector<Merge> merges = choose_merges(grid, random);
  const Polygon ground = rectangle({0, 0}, {kCitySize, kCitySize}, Edge::street);
  std::vector<Polygon> blocks;
  for (std::size_t i = 0; i < grid.columns(); ++i)
    for (std::size_t j = 0; j < grid.rows(); ++j) {
      const Merge merge = merges[i * grid.rows() + j];
      if (merge == Merge::absorbed) continue;
      const CellSides a = cell_sides(grid, i, j);
      std::vector<HalfPlane> planes;
      if (merge == Merge::with_right) {
        const CellSides b = cell_sides(grid, i + 1, j);
        planes = {a.left, a.bottom, a.top, b.right, b.bottom, b.top};
      } else if (merge == Merge::with_top) {
        const CellSides b = cell_sides(grid, i, j + 1);
        planes = {a.left, a.right, a.bottom, b.left, b.right, b.top};
      } else {
        planes = {a.left, a.right, a.bottom, a.top};
      }
      Polygon block = clip(ground, planes, Edge::street);
      if (!block.empty()) blocks.push_back(std::move(block));
    }
  return blocks;
}

// ------------------------------------------------------- avenues and plazas

struct Avenue {
  P2 through;
  P2 direction;
  double width;
};

struct Plaza {
  P2 lo, hi;
};

P2 plaza_centre(const Plaza& p) { return (p.lo + p.hi) * 0.5; }

Plaza plaza_around(P2 centre, double width, double depth) {
  return {{centre.x - width / 2, centre.y - depth / 2}, {centre.x + width / 2, centre.y + depth / 2}};
}

// The interior crossing nearest to `target`.
P2 nearest_crossing(const StreetGrid& grid, P2 target) {
  P2 best = grid.nodes[1][1];
  for (std::size_t i = 1; i < grid.columns(); ++i)
    for (std::size_t j = 1; j < grid.rows(); ++j)
      if (length(grid.nodes[i][j] - target) < length(best - target)) best = grid.nodes[i][j];
  return best;
}

// A large square where the avenues meet, and smaller ones at crossings far
// from it and from each other.
std::vector<Plaza> choose_plazas(const StreetGrid& grid, P2 hub, Random& random) {
  const double hub_size = random.uniform(85.0, 100.0);
  std::vector<Plaza> plazas{plaza_around(hub, hub_size, hub_size)};
  const int wanted = random.integer(4, 5);
  for (int attempt = 0; attempt < 300 && static_cast<int>(plazas.size()) < wanted; ++attempt) {
    const auto i = static_cast<std::size_t>(random.integer(1, static_cast<int>(grid.columns()) - 1));
    const auto j = static_cast<std::size_t>(random.integer(1, static_cast<int>(grid.rows()) - 1));
    const P2 c = grid.nodes[i][j];
    if (std::min({c.x, c.y, kCitySize - c.x, kCitySize - c.y}) < 150.0) continue;
    const bool crowded = std::any_of(plazas.begin(), plazas.end(),
                                     [&](const Plaza& p) { return length(plaza_centre(p) - c) < 280.0; });
    if (crowded) continue;
    // Separate statements: the order of evaluating arguments would depend on the compiler.
    const double width = random.uniform(55.0, 90.0);
    const double depth = random.uniform(55.0, 90.0);
    plazas.push_back(plaza_around(c, width, depth));
  }
  return plazas;
}

// Two avenues cross at the hub, well away from the grid's directions; a third
// one, sometimes, runs through the second plaza.
std::vector<Avenue> choose_avenues(P2 hub, const std::vector<Plaza>& plazas, Random& random) {
  const double first = random.uniform(25.0, 65.0), second = random.uniform(115.0, 155.0);
  std::vector<Avenue> avenues{{hub, direction_at(first), random.uniform(24.0, 27.0)},
                              {hub, direction_at(second), random.uniform(24.0, 27.0)}};
  if (plazas.size() < 2 || !random.chance(0.7)) return avenues;
  for (int attempt = 0; attempt < 50; ++attempt) {
    const double angle = random.chance(0.5) ? random.uniform(25.0, 65.0) : random.uniform(115.0, 155.0);
    if (std::abs(angle - first) < 20.0 || std::abs(angle - second) < 20.0) continue;
    avenues.push_back({plaza_centre(plazas[1]), direction_at(angle), random.uniform(24.0, 27.0)});
    break;
  }
  return avenues;
}

void keep_if_sturdy(Polygon piece, std::vector<Polygon>& out) {
  if (is_sturdy(piece, kMinPieceArea, 3.0)) out.push_back(std::move(piece));
}

std::vector<Polygon> cut_avenue(const std::vector<Polygon>& blocks, const Avenue& avenue) {
  const P2 n = left_normal(avenue.direction);
  const double centre = dot(n, avenue.through), half = avenue.width / 2;
  std::vector<Polygon> out;
  for (const Polygon& block : blocks) {
    keep_if_sturdy(clip(block, {n * -1.0, -(centre - half)}, Edge::street), out);
    keep_if_sturdy(clip(block, {n, centre + half}, Edge::street), out);
  }
  return out;
}

// A convex block minus an axis-aligned square is cut into convex pieces: what
// lies left and right of the square, and what lies below and above it. The
// last two keep an alley from the first two so no pieces touch.
std::vector<Polygon> cut_plaza(const std::vector<Polygon>& blocks, const Plaza& plaza) {
  constexpr double alley = 3.0;
  const auto keep = [](double nx, double ny, double offset) { return HalfPlane{{nx, ny}, offset}; };
  std::vector<Polygon> out;
  for (const Polygon& block : blocks) {
    const Extent ex = extent(block, {1, 0}), ey = extent(block, {0, 1});
    if (ex.hi <= plaza.lo.x || ex.lo >= plaza.hi.x || ey.hi <= plaza.lo.y || ey.lo >= plaza.hi.y) {
      out.push_back(block);
      continue;
    }
    keep_if_sturdy(clip(block, keep(-1, 0, -plaza.lo.x), Edge::street), out);
    keep_if_sturdy(clip(block, keep(1, 0, plaza.hi.x), Edge::street), out);
    const HalfPlane middle[] = {keep(1, 0, plaza.lo.x + alley), keep(-1, 0, -(plaza.hi.x - alley))};
    const Polygon strip = clip(block, middle, Edge::alley);
    if (strip.empty()) continue;
    keep_if_sturdy(clip(strip, keep(0, -1, -plaza.lo.y), Edge::street), out);
    keep_if_sturdy(clip(strip, keep(0, 1, plaza.hi.y), Edge::street), out);
  }
  return out;
}

// ---------------------------------------------------------------------- lots

struct Palette {
  int ground, brick, stone, concrete, plaster, glass;
};

// Shared by the lots of a block, so that its frontage lines up and its
// buildings look alike.
struct BlockStyle {
  double street_setback;
  double terrace_chance;
  int material;
};

BlockStyle block_style(const Palette& palette, Random& random) {
  const int materials[] = {palette.brick, palette.brick, palette.stone, palette.stone, palette.plaster,
                           palette.concrete};
  return {random.chance(0.5) ? 0.0 : random.uniform(1.0, 3.0), random.uniform(0.0, 0.45),
          materials[random.integer(0, 5)]};
}

// A row of two to five houses along the lot's longest street edge.
bool split_into_row(const Polygon& lot, Random& random, std::vector<Polygon>& lots) {
  const int front = longest_edge(lot, Edge::street);
  if (front < 0) return false;
  const P2 along = edge_direction(lot, static_cast<std::size_t>(front));
  const Extent e = extent(lot, along);
  const int count = std::min(5, static_cast<int>(e.size() / random.uniform(9.0, 13.0)));
  if (count < 2) return false;
  Polygon rest = lot;
  for (int k = 1; k < count; ++k) {
    const double cut = e.lo + e.size() * (k + random.uniform(-0.15, 0.15)) / count;
    Polygon house = clip(rest, {along * -1.0, -cut}, Edge::party);
    rest = clip(rest, {along, cut}, Edge::party);
    if (!house.empty()) lots.push_back(std::move(house));
  }
  if (!rest.empty()) lots.push_back(std::move(rest));
  return true;
}

// What every step of splitting one block shares.
struct Splitting {
  const BlockStyle& style;
  Random& random;
  std::vector<Polygon> lots;
};

// The direction of the edge giving the smallest bounding box: for the pieces
// of a grid block that is the grid's, even where an avenue cut a corner off.
P2 main_direction(const Polygon& poly) {
  P2 best = edge_direction(poly, 0);
  double best_area = 1e300;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const P2 d = edge_direction(poly, i);
    const double box = extent(poly, d).size() * extent(poly, left_normal(d)).size();
    if (box < best_area - 1e-6) {
      best = d;
      best_area = box;
    }
  }
  return best;
}

// The longest street edge slanted against `direction` (an avenue front), or -1.
int slanted_front(const Polygon& poly, P2 direction) {
  constexpr double min_sine = 0.17;  // about 10 degrees off the grid
  int best = -1;
  double best_length = 35.0;  // shorter ones are just cut corners
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const P2 d = edge_direction(poly, i);
    const double l = length(poly.point(i + 1) - poly.points[i]);
    const bool slanted = std::min(std::abs(cross(d, direction)), std::abs(dot(d, direction))) >= min_sine;
    if (poly.edges[i] == Edge::street && slanted && l > best_length) {
      best = static_cast<int>(i);
      best_length = l;
    }
  }
  return best;
}

void subdivide(Splitting& s, const Polygon& piece, std::optional<P2> frame);

// Lots along an avenue face it: a strip along the avenue is cut into lots in
// the avenue's frame, the rest of the piece keeps the grid's.
void split_off_frontage(Splitting& s, const Polygon& piece, std::size_t edge) {
  const P2 along = edge_direction(piece, edge), inward = left_normal(along);
  const double front = dot(inward, piece.points[edge]);
  const double depth = extent(piece, inward).hi - front;
  const double strip = s.random.uniform(18.0, 28.0), gap = s.random.uniform(2.2, 3.5);
  if (depth < 2 * strip + gap) {
    subdivide(s, piece, along);
    return;
  }
  subdivide(s, clip(piece, {inward * -1.0, -(front + strip)}, Edge::alley), along);
  subdivide(s, clip(piece, {inward, front + strip + gap}, Edge::alley), std::nullopt);
}

// Cuts across the longer side, with alleys, until lots are small; large
// pieces get wider lanes. Some large lots are kept for courtyard buildings.
// `frame` fixes the cutting directions once a piece faces an avenue.
void subdivide(Splitting& s, const Polygon& piece, std::optional<P2> frame) {
  if (piece.empty() || area(piece) < kMinFootprintArea) return;  // leftovers stay open
  const P2 along = frame.value_or(main_direction(piece));
  if (!frame) {
    const int slanted = slanted_front(piece, along);
    if (slanted >= 0) {
      split_off_frontage(s, piece, static_cast<std::size_t>(slanted));
      return;
    }
  }
  const P2 across = left_normal(along);
  const Extent e_along = extent(piece, along), e_across = extent(piece, across);
  const bool cut_along = e_along.size() >= e_across.size();
  const P2 axis = cut_along ? along : across;
  const Extent e = cut_along ? e_along : e_across;
  const double size = area(piece);
  const bool small = size <= kMaxLotArea * s.random.uniform(0.7, 1.4);
  const bool rectangular = size >= 0.85 * e_along.size() * e_across.size();
  const bool courtyard_lot = rectangular && size < kMaxCourtyardLot &&
                             std::min(e_along.size(), e_across.size()) >= 31.0 && s.random.chance(0.3);
  if (small || courtyard_lot || e.size() < 2 * kMinLotSide + 3.0) {
    if (small && s.random.chance(s.style.terrace_chance) && split_into_row(piece, s.random, s.lots)) return;
    s.lots.push_back(piece);
    return;
  }
  const double gap = e.size() > 90.0 ? s.random.uniform(4.0, 6.0) : s.random.uniform(2.2, 3.5);
  const double cut = std::clamp(e.lo + e.size() * s.random.uniform(0.38, 0.62), e.lo + kMinLotSide + gap / 2,
                                e.hi - kMinLotSide - gap / 2);
  subdivide(s, clip(piece, {axis * -1.0, -(cut - gap / 2)}, Edge::alley), frame);
  subdivide(s, clip(piece, {axis, cut + gap / 2}, Edge::alley), frame);
}

std::vector<Polygon> split_block(const Polygon& block, const BlockStyle& style, Random& random) {
  Splitting s{style, random, {}};
  subdivide(s, block, std::nullopt);
  return std::move(s.lots);
}

// ----------------------------------------------------------------- buildings

using Outline = std::vector<P2>;

// Local coordinates of a lot: x along its front edge, y inwards from it.
struct Frame {
  P2 origin, u, v;
  P2 to_world(P2 p) const { return origin + u * p.x + v * p.y; }
  P2 to_local(P2 p) const { return {dot(p - origin, u), dot(p - origin, v)}; }
};

void local_prism(ModelBuilder& model, const Frame& frame, const Outline& outline, double z0, double z1) {
  Outline world;
  for (const P2& p : outline) world.push_back(frame.to_world(p));
  model.prism(world, z0, z1);
}

Outline local_rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

void mirror_x(std::vector<Outline>& parts, double width) {
  for (Outline& o : parts)
    for (P2& p : o) p.x = width - p.x;
}

void mirror_y(std::vector<Outline>& parts, double depth) {
  for (Outline& o : parts)
    for (P2& p : o) p.y = depth - p.y;
}

// Each shape fills a width x depth rectangle whose front lies on y = 0, and
// every notch is at least 4 m across so no open sliver appears.
std::vector<Outline> l_shape(double width, double depth, Random& random) {
  const double bar = random.uniform(8.0, std::min(12.0, depth - 6.0));
  const double wing = random.uniform(8.0, std::min(12.0, width - 6.0));
  std::vector<Outline> parts{{{0, 0}, {width, 0}, {width, bar}, {wing, bar}, {wing, depth}, {0, depth}}};
  if (random.chance(0.5)) mirror_x(parts, width);
  return parts;
}

std::vector<Outline> u_shape(double width, double depth, Random& random) {
  const double bar = random.uniform(8.0, std::min(12.0, depth - 6.0));
  const double wing = random.uniform(7.0, std::min(11.0, (width - 8.0) / 2));
  std::vector<Outline> parts{{{0, 0},
                              {width, 0},
                              {width, depth},
                              {width - wing, depth},
                              {width - wing, bar},
                              {wing, bar},
                              {wing, depth},
                              {0, depth}}};
  if (random.chance(0.3)) mirror_y(parts, depth);  // a forecourt open to the street
  return parts;
}

std::vector<Outline> t_shape(double width, double depth, Random& random) {
  const double bar = random.uniform(8.0, std::min(12.0, depth - 6.0));
  const double stem = random.uniform(8.0, std::min(14.0, width - 10.0));
  const double middle = width / 2 + random.uniform(-1.0, 1.0) * (width - stem - 10.0) / 2;
  const double l = middle - stem / 2, r = middle + stem / 2;
  std::vector<Outline> parts{{{0, 0}, {width, 0}, {width, bar}, {r, bar}, {r, depth}, {l, depth}, {l, bar}, {0, bar}}};
  if (random.chance(0.25)) mirror_y(parts, depth);
  return parts;
}

// Four wings around a yard; half of them have a gateway in the front wing.
std::vector<Outline> courtyard(double width, double depth, Random& random) {
  const double t = random.uniform(8.0, std::min(12.0, (std::min(width, depth) - 10.0) / 2));
  std::vector<Outline> parts{local_rect(0, depth - t, width, depth), local_rect(0, t, t, depth - t),
                             local_rect(width - t, t, width, depth - t)};
  if (random.chance(0.5)) {
    const double gate = random.uniform(t + 1.0, width - t - 1.0 - kPassageWidth);
    parts.push_back(local_rect(0, 0, gate, t));
    parts.push_back(local_rect(gate + kPassageWidth, 0, width, t));
  } else {
    parts.push_back(local_rect(0, 0, width, t));
  }
  return parts;
}

struct Interval {
  double lo, hi;
};

// Where the line at height y in local coordinates crosses a convex outline.
Interval cross_section(const Outline& local, double y) {
  Interval s{1e300, -1e300};
  for (std::size_t i = 0; i < local.size(); ++i) {
    const P2 p = local[i], q = local[(i + 1) % local.size()];
    if (p.y == q.y || (p.y - y) * (q.y - y) > 0) continue;
    const double x = p.x + (y - p.y) / (q.y - p.y) * (q.x - p.x);
    s.lo = std::min(s.lo, x);
    s.hi = std::max(s.hi, x);
  }
  return s;
}

struct FrontRectangle {
  double x0 = 0, width = 0, depth = 0;
};

// The largest rectangle standing on the front edge (y = 0) inside a convex
// outline. Its side edges are bounded by the outline at y = 0 or at y = depth,
// since the outline's left edge is convex and its right edge concave in y.
FrontRectangle largest_front_rectangle(const Outline& local) {
  double top = 0;
  for (const P2& p : local) top = std::max(top, p.y);
  const Interval front = cross_section(local, 1e-7);
  FrontRectangle best;
  for (int step = 6; step <= 16; ++step) {
    const double depth = std::min(top * step / 16.0, top - 1e-7);
    const Interval back = cross_section(local, depth);
    const double lo = std::max(front.lo, back.lo), hi = std::min(front.hi, back.hi);
    if (hi > lo && (hi - lo) * depth > best.width * best.depth) best = {lo, hi - lo, depth};
  }
  return best;
}

// Picks an L, U, T or courtyard building when the footprint is nearly a
// rectangle and large enough for one; returns the parts in lot-local
// coordinates, or nothing for a plain prism.
std::vector<Outline> pick_shape(double width, double depth, Random& random) {
  struct Option {
    double weight;
    std::vector<Outline> (*make)(double, double, Random&);
  };
  std::vector<Option> options{{1.6, nullptr}};
  if (width >= 28.0 && depth >= 26.0) options.push_back({width * depth >= 750.0 ? 20.0 : 3.0, courtyard});
  if (width >= 22.0 && depth >= 14.0) options.push_back({1.2, u_shape});
  if (width >= 20.0 && depth >= 14.0) options.push_back({1.2, t_shape});
  if (width >= 14.0 && depth >= 14.0) options.push_back({1.6, l_shape});
  double total = 0;
  for (const Option& o : options) total += o.weight;
  double pick = random.uniform(0.0, total);
  for (const Option& o : options) {
    pick -= o.weight;
    if (pick < 0) return o.make ? o.make(width, depth, random) : std::vector<Outline>{};
  }
  return {};
}

bool build_shaped(ModelBuilder& model, const Polygon& footprint, double height, Random& random) {
  int front = longest_edge(footprint, Edge::street);
  if (front < 0) front = longest_edge(footprint);
  const auto f = static_cast<std::size_t>(front);
  const P2 u = edge_direction(footprint, f);
  const Frame lot_frame{footprint.points[f], u, left_normal(u)};
  Outline local;
  for (const P2& p : footprint.points) local.push_back(lot_frame.to_local(p));
  const FrontRectangle rect = largest_front_rectangle(local);
  if (rect.width * rect.depth < 0.8 * area(footprint)) return false;  // too far from a rectangle
  const std::vector<Outline> parts = pick_shape(rect.width, rect.depth, random);
  if (parts.empty()) return false;
  const Frame frame{lot_frame.to_world({rect.x0, 0}), u, left_normal(u)};
  for (const Outline& part : parts) local_prism(model, frame, part, 0.0, height);
  return true;
}

// A plain prism, sometimes with a plant room set back on its roof.
void build_plain(ModelBuilder& model, const Polygon& footprint, double height, Random& random) {
  model.prism(footprint.points, 0.0, height);
  if (!random.chance(0.2) || height > 56.0) return;
  const Polygon roof = inset(footprint, 3.0);
  if (is_sturdy(roof, 40.0, 1.5)) model.prism(roof.points, height, height + random.uniform(2.5, 4.0));
}

// A shaft set back from a podium that fills the lot.
void build_tower(ModelBuilder& model, const Polygon& footprint, double height, Random& random) {
  const double podium = random.uniform(6.0, 10.0);
  const Polygon shaft = inset(footprint, random.uniform(3.0, 5.0));
  if (!is_sturdy(shaft, 150.0, 3.0)) {
    model.prism(footprint.points, 0.0, height);
    return;
  }
  model.prism(footprint.points, 0.0, podium);
  model.prism(shaft.points, podium, height);
}

// Taller towards the hub; mostly 10-25 m, a few towers of 35-60 m.
double building_height(double centrality, bool tower, Random& random) {
  if (tower) return random.uniform(35.0, 60.0);
  if (random.chance(0.08)) return random.uniform(8.0, 10.0);
  const double base = 10.0 + 15.0 * random.uniform();
  return base + centrality * random.uniform(0.0, 7.0);
}

int building_material(double height, const BlockStyle& style, const Palette& palette, Random& random) {
  if (height >= 35.0) return random.chance(0.7) ? palette.glass : palette.concrete;
  if (random.chance(0.6)) return style.material;
  const int materials[] = {palette.brick, palette.stone, palette.concrete, palette.plaster, palette.glass};
  return materials[random.integer(0, 4)];
}

std::string building_name(int number) {
  const std::string digits = std::to_string(number);
  return "building_" + std::string(digits.size() < 4 ? 4 - digits.size() : 0, '0') + digits;
}

struct CityContext {
  Palette palette;
  P2 hub;
};

// Returns false when the lot is too small or thin to hold a building.
bool build_on_lot(ModelBuilder& model, const Polygon& lot, const BlockStyle& style, const CityContext& city,
                  Random& random, int number) {
  const bool terraced = has_edge(lot, Edge::party);
  // Terraced houses fill their lot up to the alleys so neighbours share walls
  // exactly; detached ones keep a little extra distance.
  const double alley_setback = terraced ? 0.0 : random.uniform(0.0, 1.0);
  std::vector<double> setbacks;
  for (Edge e : lot.edges)
    setbacks.push_back(e == Edge::street ? style.street_setback : e == Edge::alley ? alley_setback : 0.0);
  Polygon footprint = inset(lot, setbacks);
  // Trimming a terraced house could leave a wedge-shaped gap at its neighbour.
  if (!terraced) footprint = trim_sharp_corners(std::move(footprint));
  if (!is_sturdy(footprint, kMinFootprintArea, 2.0)) return false;

  const double centrality = std::clamp(1.0 - length(centroid(footprint) - city.hub) / 700.0, 0.0, 1.0);
  const bool tower =
      !terraced && area(footprint) >= 300.0 && random.chance(0.004 + 0.06 * centrality * centrality);
  const double height = building_height(centrality, tower, random);
  model.begin_object(building_name(number), building_material(height, style, city.palette, random));
  if (tower)
    build_tower(model, footprint, height, random);
  else if (terraced || !build_shaped(model, footprint, height, random))
    build_plain(model, footprint, height, random);
  return true;
}

Palette make_palette(ModelBuilder& model) {
  return {model.material("ground", {0.42f, 0.42f, 0.42f}), model.material("brick", {0.62f, 0.32f, 0.24f}),
          model.material("stone", {0.77f, 0.72f, 0.62f}),  model.material("concrete", {0.58f, 0.58f, 0.56f}),
          model.material("plaster", {0.87f, 0.81f, 0.69f}), model.material("glass", {0.42f, 0.56f, 0.67f})};
}

}  // namespace

void generate_city(ModelBuilder& model, Random& random) {
  const Palette palette = make_palette(model);
  model.begin_object("ground", palette.ground);
  model.box({0, 0, -0.5}, {kCitySize, kCitySize, 0});

  const StreetGrid grid = make_street_grid(random);
  std::vector<Polygon> blocks = grid_blocks(grid, random);
  const P2 hub = nearest_crossing(
      grid, {kCitySize / 2 + random.uniform(-100.0, 100.0), kCitySize / 2 + random.uniform(-100.0, 100.0)});
  const std::vector<Plaza> plazas = choose_plazas(grid, hub, random);
  for (const Avenue& avenue : choose_avenues(hub, plazas, random)) blocks = cut_avenue(blocks, avenue);
  for (const Plaza& plaza : plazas) blocks = cut_plaza(blocks, plaza);

  const CityContext city{palette, hub};
  int number = 0;
  for (const Polygon& block : blocks) {
    const BlockStyle style = block_style(palette, random);
    for (const Polygon& lot : split_block(block, style, random))
      if (build_on_lot(model, lot, style, city, random, number + 1)) ++number;
  }
}

}  // namespace throng::assetgen
