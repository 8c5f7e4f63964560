// Stage 5, convex cell optimisation (L&D 2004 §3.1): hand-made cases with a
// known answer, and property checks on random triangulations built here
// (ear-clipped star polygons, with and without Delaunay flips; random
// orthogonal grids with buildings, thin walls and leaks).

#include "throng/navmesh/cells.hpp"

#include "throng/core/geometry.hpp"
#include "throng/core/predicates.hpp"
#include "throng/core/rng.hpp"
#include "throng/core/timer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <numeric>
#include <set>
#include <utility>

namespace throng::navmesh {
namespace {

using Tri = std::array<std::uint32_t, 3>;
using VertexPair = std::pair<std::uint32_t, std::uint32_t>;

VertexPair undirected(std::uint32_t a, std::uint32_t b) { return {std::min(a, b), std::max(a, b)}; }

// ---------------------------------------------------------------------------
// Building inputs

// Triangulation from counter-clockwise triangles: neighbours from shared
// edges; hull edges and the pairs `is_wall` names are constrained.
Triangulation make_triangulation(std::vector<Vec2> points, const std::vector<Tri>& triangles,
                                 const std::function<bool(std::uint32_t, std::uint32_t)>& is_wall = {},
                                 std::vector<std::uint8_t> navigable = {}) {
  Triangulation t;
  t.vertices = std::move(points);
  t.vertex_generated.assign(t.vertices.size(), 0);
  t.triangles = triangles;
  t.navigable = navigable.empty() ? std::vector<std::uint8_t>(triangles.size(), 1) : std::move(navigable);
  std::map<VertexPair, std::pair<std::uint32_t, std::uint32_t>> directed;  // (from, to) -> (face, edge)
  for (std::uint32_t f = 0; f < triangles.size(); ++f)
    for (std::uint32_t i = 0; i < 3; ++i) directed[{triangles[f][(i + 1) % 3], triangles[f][(i + 2) % 3]}] = {f, i};
  t.neighbours.assign(triangles.size(),
                      {Triangulation::kNoNeighbour, Triangulation::kNoNeighbour, Triangulation::kNoNeighbour});
  t.constrained.assign(triangles.size(), {0, 0, 0});
  for (std::uint32_t f = 0; f < triangles.size(); ++f)
    for (std::uint32_t i = 0; i < 3; ++i) {
      const std::uint32_t a = triangles[f][(i + 1) % 3], b = triangles[f][(i + 2) % 3];
      const auto it = directed.find({b, a});
      if (it != directed.end()) t.neighbours[f][i] = static_cast<std::int32_t>(it->second.first);
      t.constrained[f][i] = it == directed.end() || (is_wall && is_wall(a, b)) ? 1 : 0;
    }
  return t;
}

bool point_in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  return orientation(a, b, p) != Orientation::clockwise && orientation(b, c, p) != Orientation::clockwise &&
         orientation(c, a, p) != Orientation::clockwise;
}

// Ear clipping of a simple counter-clockwise polygon without collinear
// consecutive vertices.
std::vector<Tri> ear_clip(const std::vector<Vec2>& polygon) {
  std::vector<std::uint32_t> ring(polygon.size());
  std::iota(ring.begin(), ring.end(), 0u);
  std::vector<Tri> triangles;
  std::size_t i = 0, stalled = 0;
  while (ring.size() > 3 && stalled <= ring.size()) {
    const std::size_t n = ring.size();
    const std::uint32_t p = ring[(i + n - 1) % n], v = ring[i % n], q = ring[(i + 1) % n];
    bool ear = orientation(polygon[p], polygon[v], polygon[q]) == Orientation::counter_clockwise;
    for (std::size_t k = 0; ear && k < n; ++k) {
      const std::uint32_t w = ring[k];
      if (w != p && w != v && w != q && point_in_triangle(polygon[w], polygon[p], polygon[v], polygon[q])) ear = false;
    }
    if (ear) {
      triangles.push_back({p, v, q});
      const std::size_t at = i % n;
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(at));
      stalled = 0;
      i = at == 0 ? n - 2 : at - 1;  // back to p: it may have become an ear
    } else {
      i = (i + 1) % n;
      ++stalled;
    }
  }
  EXPECT_EQ(ring.size(), 3u) << "ear clipping stalled";
  if (ring.size() == 3) triangles.push_back({ring[0], ring[1], ring[2]});
  return triangles;
}

double in_circle(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const Vec2 ad = a - d, bd = b - d, cd = c - d;
  return ad.squaredNorm() * cross(bd, cd) - bd.squaredNorm() * cross(ad, cd) + cd.squaredNorm() * cross(ad, bd);
}

// Lawson flips towards the Delaunay triangulation; `is_wall` edges never flip.
void flip_to_delaunay(const std::vector<Vec2>& points, std::vector<Tri>& triangles,
                      const std::function<bool(std::uint32_t, std::uint32_t)>& is_wall) {
  for (int pass = 0; pass < 200; ++pass) {
    std::map<VertexPair, std::pair<std::uint32_t, std::uint32_t>> directed;
    for (std::uint32_t f = 0; f < triangles.size(); ++f)
      for (std::uint32_t i = 0; i < 3; ++i) directed[{triangles[f][(i + 1) % 3], triangles[f][(i + 2) % 3]}] = {f, i};
    std::vector<bool> touched(triangles.size(), false);
    bool flipped = false;
    for (const auto& [edge, fe] : directed) {
      const auto [f, i] = fe;
      const auto other = directed.find({edge.second, edge.first});
      if (other == directed.end() || touched[f] || touched[other->second.first] || is_wall(edge.first, edge.second))
        continue;
      const auto [g, j] = other->second;
      const std::uint32_t a = edge.first, b = edge.second, c = triangles[f][i], d = triangles[g][j];
      // f = (c, a, b), g = (d, b, a); flip ab to cd if d is inside f's circle.
      if (in_circle(points[c], points[a], points[b], points[d]) <= 1e-9) continue;
      if (orientation(points[c], points[a], points[d]) != Orientation::counter_clockwise ||
          orientation(points[d], points[b], points[c]) != Orientation::counter_clockwise)
        continue;
      triangles[f] = {c, a, d};
      triangles[g] = {d, b, c};
      touched[f] = touched[g] = true;
      flipped = true;
    }
    if (!flipped) return;
  }
}

// A star-shaped polygon of `spikes` spikes around the origin: alternate
// radii, angles in strictly increasing order, so it is simple.
std::vector<Vec2> star_polygon(Rng& rng, std::size_t spikes) {
  std::vector<Vec2> polygon;
  const std::size_t n = 2 * spikes;
  for (std::size_t k = 0; k < n; ++k) {
    const double angle =
        (static_cast<double>(k) + rng.uniform(0.1, 0.9)) * 2 * std::numbers::pi / static_cast<double>(n);
    const double radius = k % 2 == 0 ? rng.uniform(6, 20) : rng.uniform(1, 6);
    polygon.emplace_back(radius * std::cos(angle), radius * std::sin(angle));
  }
  return polygon;
}

Triangulation star_triangulation(std::uint64_t seed, std::size_t spikes, bool delaunay) {
  Rng rng(seed);
  const std::vector<Vec2> polygon = star_polygon(rng, spikes);
  std::vector<Tri> triangles = ear_clip(polygon);
  const auto n = static_cast<std::uint32_t>(polygon.size());
  const auto is_polygon_edge = [n](std::uint32_t a, std::uint32_t b) { return (a + 1) % n == b || (b + 1) % n == a; };
  if (delaunay) flip_to_delaunay(polygon, triangles, is_polygon_edge);
  return make_triangulation(polygon, triangles, is_polygon_edge);
}

struct GridOptions {
  std::uint32_t nx = 20, ny = 20;
  double min_width = 0.5, max_width = 3;  // of columns and rows [m]
  double jitter = 0;                      // of interior vertices, as a fraction of min_width
  std::uint32_t buildings = 6;            // random blocked rectangles (non-navigable faces)
  std::uint32_t building_fraction = 4;    // a building spans up to 1/this of the grid per axis
  double thin_wall_share = 0;             // interior grid edges made constraints
  double leak_share = 0;                  // navigable/blocked edges left free (must act as walls)
};

// A random orthogonal city: a grid of rectangles of random widths, blocked
// rectangles for buildings, each square split along a random diagonal.
Triangulation grid_triangulation(std::uint64_t seed, const GridOptions& o) {
  Rng rng(seed);
  std::vector<double> xs{0}, ys{0};
  for (std::uint32_t i = 0; i < o.nx; ++i) xs.push_back(xs.back() + rng.uniform(o.min_width, o.max_width));
  for (std::uint32_t j = 0; j < o.ny; ++j) ys.push_back(ys.back() + rng.uniform(o.min_width, o.max_width));
  const auto vid = [&](std::uint32_t i, std::uint32_t j) { return j * (o.nx + 1) + i; };
  std::vector<Vec2> points;
  for (std::uint32_t j = 0; j <= o.ny; ++j)
    for (std::uint32_t i = 0; i <= o.nx; ++i) {
      const bool interior = i > 0 && j > 0 && i < o.nx && j < o.ny;
      const double r = interior ? o.jitter * o.min_width : 0;
      points.emplace_back(xs[i] + (r > 0 ? rng.uniform(-r, r) : 0), ys[j] + (r > 0 ? rng.uniform(-r, r) : 0));
    }
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(o.nx) * o.ny, 0);
  for (std::uint32_t b = 0; b < o.buildings; ++b) {
    const auto w = static_cast<std::uint32_t>(rng.below(std::max(1u, o.nx / o.building_fraction))) + 1;
    const auto h = static_cast<std::uint32_t>(rng.below(std::max(1u, o.ny / o.building_fraction))) + 1;
    const auto i0 = static_cast<std::uint32_t>(rng.below(o.nx - w + 1));
    const auto j0 = static_cast<std::uint32_t>(rng.below(o.ny - h + 1));
    for (std::uint32_t j = j0; j < j0 + h; ++j)
      for (std::uint32_t i = i0; i < i0 + w; ++i) blocked[j * o.nx + i] = 1;
  }
  std::vector<Tri> triangles;
  std::vector<std::uint8_t> navigable;
  std::map<VertexPair, std::uint8_t> square_navigable_sides;  // grid edge -> how many navigable squares touch it
  for (std::uint32_t j = 0; j < o.ny; ++j)
    for (std::uint32_t i = 0; i < o.nx; ++i) {
      const std::uint32_t a = vid(i, j), b = vid(i + 1, j), c = vid(i + 1, j + 1), d = vid(i, j + 1);
      const bool nav = !blocked[j * o.nx + i];
      if (rng.below(2) == 0) {
        triangles.push_back({a, b, c});
        triangles.push_back({a, c, d});
      } else {
        triangles.push_back({a, b, d});
        triangles.push_back({b, c, d});
      }
      navigable.insert(navigable.end(), 2, static_cast<std::uint8_t>(nav));
      if (nav)
        for (const VertexPair& e : {undirected(a, b), undirected(b, c), undirected(c, d), undirected(d, a)})
          ++square_navigable_sides[e];
    }
  // Walls: grid edges between a navigable and a blocked square (unless
  // leaking), and a share of edges between two navigable squares.
  std::map<VertexPair, bool> wall;
  for (const auto& [e, sides] : square_navigable_sides)
    wall[e] = sides == 1 ? rng.uniform() >= o.leak_share : rng.uniform() < o.thin_wall_share;
  return make_triangulation(
      points, triangles,
      [&wall](std::uint32_t a, std::uint32_t b) {
        const auto it = wall.find(undirected(a, b));
        return it != wall.end() && it->second;
      },
      navigable);
}

// ---------------------------------------------------------------------------
// Checking outputs

Polygon2 polygon_of(const CellMesh& m, const ConvexCell& c) {
  Polygon2 p;
  for (const std::uint32_t v : c.vertices) p.vertices.push_back(m.vertices[v]);
  return p;
}

double triangle_area(const Triangulation& t, std::size_t f) {
  const auto& tri = t.triangles[f];
  return cross(t.vertices[tri[1]] - t.vertices[tri[0]], t.vertices[tri[2]] - t.vertices[tri[0]]) / 2;
}

double navigable_area(const Triangulation& t) {
  double area = 0;
  for (std::size_t f = 0; f < t.size(); ++f)
    if (t.navigable[f]) area += triangle_area(t, f);
  return area;
}

// Every edge of a navigable face, as the stage must read it.
enum class EdgeKind { wall, free };
std::map<VertexPair, EdgeKind> navigable_edges(const Triangulation& t) {
  std::map<VertexPair, EdgeKind> kinds;
  for (std::uint32_t f = 0; f < t.size(); ++f) {
    if (!t.navigable[f]) continue;
    for (std::uint32_t i = 0; i < 3; ++i) {
      const VertexPair e = undirected(t.triangles[f][(i + 1) % 3], t.triangles[f][(i + 2) % 3]);
      const std::int32_t n = t.neighbours[f][i];
      const bool free = !t.constrained[f][i] && n >= 0 && t.navigable[static_cast<std::size_t>(n)];
      kinds[e] = free ? EdgeKind::free : EdgeKind::wall;
    }
  }
  return kinds;
}

struct Sampler {
  const CellMesh& mesh;
  std::vector<Aabb2> bounds;

  explicit Sampler(const CellMesh& m) : mesh(m) {
    for (const ConvexCell& c : m.cells) bounds.push_back(polygon_of(m, c).bounds());
  }
  // (cells with p strictly inside, cells with p on the boundary)
  std::pair<int, int> locate(const Vec2& p) const {
    int inside = 0, boundary = 0;
    for (std::size_t k = 0; k < mesh.cells.size(); ++k) {
      if (!bounds[k].contains(p)) continue;
      const PolygonSide side = locate_in_polygon(polygon_of(mesh, mesh.cells[k]), p);
      inside += side == PolygonSide::inside ? 1 : 0;
      boundary += side == PolygonSide::boundary ? 1 : 0;
    }
    return {inside, boundary};
  }
};

void check_cells_convex_and_areas(const Triangulation& t, const CellMesh& m) {
  double total = 0;
  for (std::size_t k = 0; k < m.cells.size(); ++k) {
    const ConvexCell& c = m.cells[k];
    ASSERT_GE(c.vertices.size(), 3u) << "cell " << k;
    ASSERT_EQ(c.vertices.size(), c.edge_portal.size()) << "cell " << k;
    const Polygon2 p = polygon_of(m, c);
    EXPECT_TRUE(is_convex(p)) << "cell " << k << " is not convex";
    EXPECT_GT(p.signed_area(), 0) << "cell " << k << " is not counter-clockwise";
    EXPECT_NEAR(c.area, p.signed_area(), 1e-9 * std::max(1.0, c.area)) << "cell " << k;
    total += c.area;
  }
  const double expected = navigable_area(t);
  EXPECT_NEAR(total, expected, 1e-9 * expected) << "cells overlap or leave gaps";
}

// Random points: those in navigable faces lie in exactly one cell or on a
// boundary; those in blocked faces lie in none.
void check_sample_points(const Triangulation& t, const CellMesh& m, std::uint64_t seed, int samples) {
  const Sampler sampler(m);
  Rng rng(seed, 7);
  for (int s = 0; s < samples; ++s) {
    const auto f = static_cast<std::size_t>(rng.below(t.size()));
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const auto& tri = t.triangles[f];
    const Vec2 p = t.vertices[tri[0]] + u * (t.vertices[tri[1]] - t.vertices[tri[0]]) +
                   v * (t.vertices[tri[2]] - t.vertices[tri[0]]);
    const auto [inside, boundary] = sampler.locate(p);
    if (t.navigable[f]) {
      EXPECT_LE(inside, 1) << "cells overlap at (" << p.x() << ", " << p.y() << ")";
      EXPECT_TRUE(inside == 1 || boundary >= 1) << "navigable point in no cell: (" << p.x() << ", " << p.y() << ")";
    } else {
      EXPECT_EQ(inside, 0) << "blocked point in a cell: (" << p.x() << ", " << p.y() << ")";
    }
  }
}

// Portals: each joins its two cells along matching runs of edges, a -> b
// counter-clockwise in cells[0], and no other cell refers to it.
void check_portals(const CellMesh& m) {
  std::vector<std::set<std::uint32_t>> users(m.portals.size());
  for (std::uint32_t k = 0; k < m.cells.size(); ++k)
    for (const std::int32_t p : m.cells[k].edge_portal) {
      if (p == CellMesh::kNoPortal) continue;
      ASSERT_GE(p, 0);
      ASSERT_LT(static_cast<std::size_t>(p), m.portals.size());
      users[static_cast<std::size_t>(p)].insert(k);
    }
  for (std::size_t p = 0; p < m.portals.size(); ++p) {
    const Portal& portal = m.portals[p];
    ASSERT_NE(portal.cells[0], portal.cells[1]) << "portal " << p;
    EXPECT_EQ(users[p], (std::set<std::uint32_t>{portal.cells[0], portal.cells[1]})) << "portal " << p;
    EXPECT_NEAR(portal.width, (m.vertices[portal.b] - m.vertices[portal.a]).norm(), 1e-12) << "portal " << p;
    // The run of the portal's edges in each cell, as a vertex chain.
    std::array<std::vector<std::uint32_t>, 2> chains;
    for (int side = 0; side < 2; ++side) {
      const ConvexCell& c = m.cells[portal.cells[static_cast<std::size_t>(side)]];
      const std::size_t n = c.vertices.size();
      std::size_t start = 0;  // first edge of the run
      while (start < n && !(c.edge_portal[start] == static_cast<std::int32_t>(p) &&
                            c.edge_portal[(start + n - 1) % n] != static_cast<std::int32_t>(p)))
        ++start;
      ASSERT_LT(start, n) << "portal " << p << " has no run start in cell "
                          << portal.cells[static_cast<std::size_t>(side)];
      std::size_t run = 0;
      while (run < n && c.edge_portal[(start + run) % n] == static_cast<std::int32_t>(p)) ++run;
      std::size_t total = 0;
      for (const std::int32_t e : c.edge_portal) total += e == static_cast<std::int32_t>(p) ? 1 : 0;
      EXPECT_EQ(run, total) << "portal " << p << " is not contiguous in a cell";
      for (std::size_t k = 0; k <= run; ++k)
        chains[static_cast<std::size_t>(side)].push_back(c.vertices[(start + k) % n]);
      for (std::size_t k = 1; k + 1 < chains[static_cast<std::size_t>(side)].size(); ++k)
        EXPECT_EQ(orientation(m.vertices[chains[static_cast<std::size_t>(side)][0]],
                              m.vertices[chains[static_cast<std::size_t>(side)][k]],
                              m.vertices[chains[static_cast<std::size_t>(side)].back()]),
                  Orientation::collinear)
            << "portal " << p << " is not straight";
    }
    EXPECT_EQ(chains[0].front(), portal.a) << "portal " << p;
    EXPECT_EQ(chains[0].back(), portal.b) << "portal " << p;
    std::reverse(chains[1].begin(), chains[1].end());
    EXPECT_EQ(chains[0], chains[1]) << "portal " << p << ": the two cells' edges do not match 1:1";
  }
}

// Index of every triangulation vertex by its coordinates (the generators
// never repeat a point).
std::map<std::pair<double, double>, std::uint32_t> vertex_lookup(const Triangulation& t) {
  std::map<std::pair<double, double>, std::uint32_t> lookup;
  for (std::uint32_t v = 0; v < t.vertices.size(); ++v) lookup[{t.vertices[v].x(), t.vertices[v].y()}] = v;
  return lookup;
}

// Cell edges are triangulation edges (no T-junctions): walls on walls,
// portals on free edges; every wall of the navigable area bounds exactly one
// cell; every free edge is inside a cell or bounds two. Returns the free
// edges that no cell boundary holds (the cells' interiors).
std::set<VertexPair> check_edges_against_input(const Triangulation& t, const CellMesh& m) {
  const auto lookup = vertex_lookup(t);
  const auto kinds = navigable_edges(t);
  std::map<VertexPair, int> uses;
  for (std::size_t k = 0; k < m.cells.size(); ++k) {
    const ConvexCell& c = m.cells[k];
    for (std::size_t i = 0; i < c.vertices.size(); ++i) {
      const Vec2& a = m.vertices[c.vertices[i]];
      const Vec2& b = m.vertices[c.vertices[(i + 1) % c.vertices.size()]];
      const VertexPair e = undirected(lookup.at({a.x(), a.y()}), lookup.at({b.x(), b.y()}));
      const auto kind = kinds.find(e);
      if (kind == kinds.end()) {
        ADD_FAILURE() << "cell " << k << " edge " << i << " is no edge of a navigable face";
        continue;
      }
      ++uses[e];
      if (kind->second == EdgeKind::wall)
        EXPECT_EQ(c.edge_portal[i], CellMesh::kNoPortal) << "cell " << k << " has a portal on a wall";
      else
        EXPECT_NE(c.edge_portal[i], CellMesh::kNoPortal) << "cell " << k << " has a free edge that is no portal";
    }
  }
  std::set<VertexPair> interior;
  for (const auto& [e, kind] : kinds) {
    const auto it = uses.find(e);
    const int n = it == uses.end() ? 0 : it->second;
    if (kind == EdgeKind::wall) {
      // A wall between two navigable faces bounds a cell on each side.
      EXPECT_GE(n, 1) << "wall " << e.first << "-" << e.second << " lies inside a cell";
    } else {
      EXPECT_TRUE(n == 0 || n == 2) << "free edge " << e.first << "-" << e.second << " used " << n << " times";
      if (n == 0) interior.insert(e);
    }
  }
  return interior;
}

// Merge condition (2) on the result: each cell's triangles are connected
// through interior free edges longer than every free edge on its boundary
// (the merges that built it), and triangles grouped by interior edges are the
// cells (same count, same areas).
void check_condition_two(const Triangulation& t, const CellMesh& m, const std::set<VertexPair>& interior) {
  // Group faces by interior edges.
  std::vector<std::uint32_t> group(t.size());
  std::iota(group.begin(), group.end(), 0u);
  const std::function<std::uint32_t(std::uint32_t)> find = [&](std::uint32_t f) {
    while (group[f] != f) f = group[f] = group[group[f]];
    return f;
  };
  const auto length = [&](const VertexPair& e) { return (t.vertices[e.first] - t.vertices[e.second]).norm(); };
  std::map<VertexPair, std::vector<std::uint32_t>> faces_of_edge;
  for (std::uint32_t f = 0; f < t.size(); ++f)
    if (t.navigable[f])
      for (std::uint32_t i = 0; i < 3; ++i)
        faces_of_edge[undirected(t.triangles[f][(i + 1) % 3], t.triangles[f][(i + 2) % 3])].push_back(f);
  for (const VertexPair& e : interior) {
    const auto& faces = faces_of_edge.at(e);
    ASSERT_EQ(faces.size(), 2u);
    group[find(faces[0])] = find(faces[1]);
  }
  // Group -> area; match cells by a sample point of the group.
  std::map<std::uint32_t, double> group_area;
  std::map<std::uint32_t, std::vector<std::uint32_t>> group_faces;
  for (std::uint32_t f = 0; f < t.size(); ++f)
    if (t.navigable[f]) {
      group_area[find(f)] += triangle_area(t, f);
      group_faces[find(f)].push_back(f);
    }
  ASSERT_EQ(group_area.size(), m.cells.size()) << "interior edges do not group the faces into the cells";
  std::vector<double> areas_a, areas_b;
  for (const auto& [g, a] : group_area) areas_a.push_back(a);
  for (const ConvexCell& c : m.cells) areas_b.push_back(c.area);
  std::sort(areas_a.begin(), areas_a.end());
  std::sort(areas_b.begin(), areas_b.end());
  for (std::size_t k = 0; k < areas_a.size(); ++k)
    EXPECT_NEAR(areas_a[k], areas_b[k], 1e-9 * std::max(1.0, areas_b[k]));
  // The longest boundary free edge of each group, from the portal edges.
  std::map<std::uint32_t, double> longest_boundary;
  for (const auto& [e, faces] : faces_of_edge) {
    if (interior.count(e) || faces.size() != 2 || find(faces[0]) == find(faces[1])) continue;
    const auto kinds_free = [&] {
      for (std::uint32_t i = 0; i < 3; ++i) {
        const auto& tri = t.triangles[faces[0]];
        if (undirected(tri[(i + 1) % 3], tri[(i + 2) % 3]) == e) return !t.constrained[faces[0]][i];
      }
      return false;
    }();
    if (!kinds_free) continue;
    for (const std::uint32_t f : faces) longest_boundary[find(f)] = std::max(longest_boundary[find(f)], length(e));
  }
  // Connectivity through long interior edges only.
  std::vector<std::uint32_t> strong(t.size());
  std::iota(strong.begin(), strong.end(), 0u);
  const std::function<std::uint32_t(std::uint32_t)> find_strong = [&](std::uint32_t f) {
    while (strong[f] != f) f = strong[f] = strong[strong[f]];
    return f;
  };
  for (const VertexPair& e : interior) {
    const auto& faces = faces_of_edge.at(e);
    const std::uint32_t g = find(faces[0]);
    if (length(e) >= longest_boundary[g]) strong[find_strong(faces[0])] = find_strong(faces[1]);
  }
  for (const auto& [g, faces] : group_faces) {
    std::set<std::uint32_t> parts;
    for (const std::uint32_t f : faces) parts.insert(find_strong(f));
    EXPECT_EQ(parts.size(), 1u) << "a cell of " << faces.size()
                                << " triangles was merged across a free edge shorter than its boundary's "
                                << longest_boundary[g];
  }
}

void check_all(const Triangulation& t, const CellMesh& m, std::uint64_t seed, int samples = 300) {
  SCOPED_TRACE("cells: " + std::to_string(m.cells.size()) + ", portals: " + std::to_string(m.portals.size()));
  check_cells_convex_and_areas(t, m);
  check_portals(m);
  const std::set<VertexPair> interior = check_edges_against_input(t, m);
  check_condition_two(t, m, interior);
  check_sample_points(t, m, seed, samples);
}

bool same_mesh(const CellMesh& x, const CellMesh& y) {
  if (x.vertices != y.vertices || x.level_heights != y.level_heights || x.cells.size() != y.cells.size() ||
      x.portals.size() != y.portals.size())
    return false;
  for (std::size_t k = 0; k < x.cells.size(); ++k)
    if (x.cells[k].vertices != y.cells[k].vertices || x.cells[k].edge_portal != y.cells[k].edge_portal ||
        x.cells[k].level != y.cells[k].level || x.cells[k].area != y.cells[k].area)
      return false;
  for (std::size_t p = 0; p < x.portals.size(); ++p)
    if (x.portals[p].a != y.portals[p].a || x.portals[p].b != y.portals[p].b ||
        x.portals[p].cells != y.portals[p].cells || x.portals[p].width != y.portals[p].width)
      return false;
  return true;
}

CellMesh merge(const Triangulation& t, std::uint32_t level = 0, double height = 0) {
  BakeContext context;
  return merge_cells(t, level, height, context);
}

std::vector<const Portal*> portals_of_width(const CellMesh& m, double width) {
  std::vector<const Portal*> found;
  for (const Portal& p : m.portals)
    if (std::abs(p.width - width) < 1e-12) found.push_back(&p);
  return found;
}

// ---------------------------------------------------------------------------
// Hand-made cases

TEST(MergeCells, SquareOfTwoTrianglesIsOneCell) {
  const Triangulation t = make_triangulation({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 1, 2}, {0, 2, 3}});
  BakeContext context;
  const CellMesh m = merge_cells(t, 0, 2.5, context);
  ASSERT_EQ(m.cells.size(), 1u);
  EXPECT_EQ(m.cells[0].vertices.size(), 4u);
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_TRUE(m.portals.empty());
  EXPECT_NEAR(m.cells[0].area, 1.0, 1e-15);
  EXPECT_EQ(m.level_heights, std::vector<double>{2.5});
  EXPECT_EQ(context.count("cells"), 1);
  EXPECT_EQ(context.count("portals"), 0);
  ASSERT_EQ(context.times().size(), 1u);
  EXPECT_EQ(context.times()[0].stage, "cells");
  check_all(t, m, 1);
}

TEST(MergeCells, FanTriangulatedRectangleIsOneCellKeepingCollinearVertices) {
  // A 4 x 3 room, extra vertices on the two sides away from the fan's apex
  // (0, 0): a convex polygon, so one cell with every vertex on its loop.
  std::vector<Vec2> points{{0, 0}, {4, 0}, {4, 0.7}, {4, 1.3}, {4, 2.2}, {4, 3}, {3.1, 3}, {2.4, 3}, {1.2, 3}, {0, 3}};
  std::vector<Tri> triangles;
  for (std::uint32_t k = 1; k + 1 < points.size(); ++k) triangles.push_back({0, k, k + 1});
  const Triangulation t = make_triangulation(points, triangles);
  const CellMesh m = merge(t, 2, 6.0);
  ASSERT_EQ(m.cells.size(), 1u);
  EXPECT_EQ(m.cells[0].vertices.size(), points.size());
  EXPECT_TRUE(m.portals.empty());
  EXPECT_NEAR(m.cells[0].area, 12.0, 1e-12);
  EXPECT_EQ(m.cells[0].level, 2u);
  EXPECT_EQ(m.level_heights, (std::vector<double>{0, 0, 6.0}));
  check_all(t, m, 2);
}

TEST(MergeCells, LShapeIsSeveralConvexCells) {
  const std::vector<Vec2> polygon{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  const Triangulation t = make_triangulation(polygon, ear_clip(polygon));
  const CellMesh m = merge(t);
  EXPECT_GE(m.cells.size(), 2u);
  EXPECT_GE(m.portals.size(), 1u);
  check_all(t, m, 3);
}

TEST(MergeCells, ConstrainedDiagonalSplitsTheSquare) {
  // A thin wall between two navigable faces is no free segment.
  const Triangulation t = make_triangulation({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 1, 2}, {0, 2, 3}},
                                             [](std::uint32_t a, std::uint32_t b) { return a + b == 2; });
  const CellMesh m = merge(t);
  EXPECT_EQ(m.cells.size(), 2u);
  EXPECT_TRUE(m.portals.empty());
  check_all(t, m, 4);
}

TEST(MergeCells, FreeEdgeTowardsABlockedFaceIsAWall) {
  Triangulation t = make_triangulation({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 1, 2}, {0, 2, 3}}, {}, {1, 0});
  const CellMesh m = merge(t);
  ASSERT_EQ(m.cells.size(), 1u);
  EXPECT_EQ(m.cells[0].vertices.size(), 3u);
  EXPECT_TRUE(m.portals.empty());
  EXPECT_EQ(m.cells[0].edge_portal, (std::vector<std::int32_t>(3, CellMesh::kNoPortal)));
  EXPECT_EQ(m.vertices.size(), 3u) << "only used vertices are kept";
  check_all(t, m, 5);
}

TEST(MergeCells, ShortDoorStaysAPortalThoughTheUnionIsConvex) {
  // An arrowhead: T_A below the door P0-P1 (width 1), T_B above it, T_C and
  // T_D beyond T_B's long free sides (their unions with T_B are not convex).
  // T_A ∪ T_B is convex, but condition (2) keeps the door: T_B's free sides
  // are longer than it.
  const std::vector<Vec2> points{{0, 0}, {1, 0}, {0.5, -0.3}, {0.5, 3}, {3, -0.5}, {-2, -0.5}};
  const std::vector<Tri> triangles{{0, 2, 1}, {0, 1, 3}, {1, 4, 3}, {0, 3, 5}};
  const Triangulation t = make_triangulation(points, triangles);
  ASSERT_TRUE(is_convex(Polygon2{{points[0], points[2], points[1], points[3]}})) << "the test needs a convex union";
  const CellMesh m = merge(t);
  EXPECT_EQ(m.cells.size(), 4u);
  const auto doors = portals_of_width(m, 1.0);
  ASSERT_EQ(doors.size(), 1u);
  EXPECT_NEAR(m.cells[doors[0]->cells[0]].area + m.cells[doors[0]->cells[1]].area, 0.15 + 1.5, 1e-12);
  check_all(t, m, 6);
}

TEST(MergeCells, RoomsJoinedByANarrowPassageKeepTheDoors) {
  // Two 10 x 10 rooms joined by a 2 m long, 1 m wide passage; each room is
  // fanned and Delaunay flipped on its own, the passage is two triangles.
  const std::vector<Vec2> left{{0, 0}, {10, 0}, {10, 4.5}, {10, 5.5}, {10, 10}, {0, 10}};
  const std::vector<Vec2> right{{12, 0}, {22, 0}, {22, 10}, {12, 10}, {12, 5.5}, {12, 4.5}};
  const auto room_wall = [](std::uint32_t a, std::uint32_t b) { return (a + 1) % 6 == b || (b + 1) % 6 == a; };
  std::vector<Tri> left_triangles{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}};
  std::vector<Tri> right_triangles{{2, 3, 4}, {2, 4, 5}, {2, 5, 0}, {2, 0, 1}};
  flip_to_delaunay(left, left_triangles, room_wall);
  flip_to_delaunay(right, right_triangles, room_wall);
  std::vector<Vec2> points = left;
  points.insert(points.end(), right.begin(), right.end());
  std::vector<Tri> triangles = left_triangles;
  for (const Tri& tri : right_triangles) triangles.push_back({tri[0] + 6, tri[1] + 6, tri[2] + 6});
  triangles.push_back({2, 11, 10});                               // (10,4.5) (12,4.5) (12,5.5)
  triangles.push_back({2, 10, 3});                                // (10,4.5) (12,5.5) (10,5.5)
  const Triangulation t = make_triangulation(points, triangles);  // the passage's sides are hull edges
  const CellMesh m = merge(t);
  const auto doors = portals_of_width(m, 1.0);
  ASSERT_EQ(doors.size(), 2u);
  // Both doors open into the same passage cell, a 2 x 1 rectangle.
  const std::set<std::uint32_t> left_cells{doors[0]->cells[0], doors[0]->cells[1]};
  std::uint32_t passage = 0;
  for (const std::uint32_t c : {doors[1]->cells[0], doors[1]->cells[1]})
    if (left_cells.count(c)) passage = c;
  EXPECT_TRUE(left_cells.count(passage));
  EXPECT_NEAR(m.cells[passage].area, 2.0, 1e-12);
  for (const Portal& p : m.portals) EXPECT_GE(p.width, 1.0 - 1e-12) << "nothing narrower than the door";
  check_all(t, m, 7);
}

TEST(MergeCells, CollinearSharedEdgesFormOnePortal) {
  // A 2 x 3 room fanned from (0,0) beside a taller 1 x 5 strip fanned from
  // (3,-1): they share three collinear edges on x = 2 and their union is not
  // convex, so one portal of width 3 made of three edges on each side.
  const std::vector<Vec2> points{{0, 0}, {2, 0}, {2, 1}, {2, 2}, {2, 3}, {0, 3}, {2, -1}, {3, -1}, {3, 4}, {2, 4}};
  const std::vector<Tri> triangles{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}, {7, 8, 9},
                                   {7, 9, 4}, {7, 4, 3}, {7, 3, 2}, {7, 2, 1}, {7, 1, 6}};
  const Triangulation t = make_triangulation(points, triangles);
  const CellMesh m = merge(t);
  ASSERT_EQ(m.cells.size(), 2u);
  ASSERT_EQ(m.portals.size(), 1u);
  EXPECT_NEAR(m.portals[0].width, 3.0, 1e-15);
  for (const ConvexCell& c : m.cells) EXPECT_EQ(std::count(c.edge_portal.begin(), c.edge_portal.end(), 0), 3);
  check_all(t, m, 8);
}

TEST(MergeCells, MergeAcrossACollinearChainRemovesItsMiddleVertex) {
  // A 2 x 2 square fanned from (0,0) beside a 1 x 2 strip fanned from (3,0),
  // sharing x = 2 split at (2,1): the union is a 3 x 2 rectangle.
  const std::vector<Vec2> points{{0, 0}, {2, 0}, {2, 1}, {2, 2}, {0, 2}, {3, 0}, {3, 2}};
  const std::vector<Tri> triangles{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {5, 6, 3}, {5, 3, 2}, {5, 2, 1}};
  {
    const Triangulation t = make_triangulation(points, triangles);
    const CellMesh m = merge(t);
    ASSERT_EQ(m.cells.size(), 1u);
    EXPECT_EQ(m.cells[0].vertices.size(), 6u) << "(2,1) is inside, (2,0) and (2,2) stay on the loop";
    EXPECT_NEAR(m.cells[0].area, 6.0, 1e-12);
    EXPECT_TRUE(m.portals.empty());
    check_all(t, m, 9);
  }
  {
    // Half of the shared side is a wall: the union would hold a slit.
    const Triangulation t = make_triangulation(points, triangles, [](std::uint32_t a, std::uint32_t b) {
      return undirected(a, b) == VertexPair{2, 3};
    });
    const CellMesh m = merge(t);
    ASSERT_EQ(m.cells.size(), 2u);
    ASSERT_EQ(m.portals.size(), 1u);
    EXPECT_NEAR(m.portals[0].width, 1.0, 1e-15);
    check_all(t, m, 10);
  }
}

// ---------------------------------------------------------------------------
// Random inputs

TEST(MergeCells, StarPolygonsEarClipped) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Triangulation t = star_triangulation(seed, 20 + 10 * seed, false);
    check_all(t, merge(t), seed);
  }
}

TEST(MergeCells, StarPolygonsDelaunay) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Triangulation t = star_triangulation(100 + seed, 20 + 10 * seed, true);
    check_all(t, merge(t), seed);
  }
}

TEST(MergeCells, OrthogonalGrids) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    GridOptions o;
    o.buildings = static_cast<std::uint32_t>(seed % 8);
    const Triangulation t = grid_triangulation(seed, o);
    const CellMesh m = merge(t);
    // A rectangle's diagonal is longer than its sides: its two triangles
    // always merge. (Equal row heights tie, and ties never merge.)
    std::size_t navigable = 0;
    for (const std::uint8_t n : t.navigable) navigable += n;
    EXPECT_LE(m.cells.size(), navigable / 2);
    check_all(t, m, seed);
  }
}

TEST(MergeCells, EqualSquaresTiesAndCollinearRuns) {
  // Unit squares: every length ties, every wall is a collinear run.
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    GridOptions o;
    o.nx = o.ny = 12;
    o.min_width = o.max_width = 1;
    const Triangulation t = grid_triangulation(seed, o);
    check_all(t, merge(t), seed);
  }
}

TEST(MergeCells, JitteredGridsWithThinWallsAndLeaks) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    GridOptions o;
    o.nx = o.ny = 25;
    o.jitter = seed % 2 == 0 ? 0.2 : 0;
    o.thin_wall_share = 0.1;
    o.leak_share = 0.3;
    const Triangulation t = grid_triangulation(1000 + seed, o);
    check_all(t, merge(t), seed);
  }
}

TEST(MergeCells, SameInputSameOutput) {
  GridOptions o;
  o.jitter = 0.2;
  o.thin_wall_share = 0.05;
  const Triangulation grid = grid_triangulation(77, o);
  EXPECT_TRUE(same_mesh(merge(grid), merge(grid)));
  const Triangulation star = star_triangulation(78, 150, true);
  EXPECT_TRUE(same_mesh(merge(star), merge(star)));
  EXPECT_FALSE(same_mesh(merge(grid), merge(star)));
}

TEST(MergeCells, HundredThousandTrianglesWellUnderASecond) {
  GridOptions o;
  o.nx = o.ny = 240;  // 115,200 triangles, about a tenth blocked
  o.jitter = 0.2;
  o.buildings = 150;
  o.building_fraction = 20;
  o.thin_wall_share = 0.02;
  const Triangulation t = grid_triangulation(2024, o);
  std::size_t navigable = 0;
  for (const std::uint8_t n : t.navigable) navigable += n;
  BakeContext context;
  const Stopwatch watch;
  const CellMesh m = merge_cells(t, 0, 0, context);
  const double seconds = watch.seconds();
  std::printf("merge_cells: %zu navigable triangles -> %zu cells, %zu portals in %.3f s\n", navigable, m.cells.size(),
              m.portals.size(), seconds);
  EXPECT_LT(seconds, 1.0);
  check_cells_convex_and_areas(t, m);
  check_portals(m);
}

TEST(MergeCells, LargeConvexFanIsOneCellQuickly) {
  // Every merge removes the growing cell's longest free edge: finding the
  // next longest must not rescan the loop (that was quadratic: 3.6 s here).
  const std::uint32_t n = 50000;
  std::vector<Vec2> points;
  for (std::uint32_t k = 0; k < n; ++k) {
    const double angle = 2 * std::numbers::pi * (static_cast<double>(k) + 0.3 * std::sin(1.7 * k)) / n;
    points.emplace_back(100 * std::cos(angle), 100 * std::sin(angle));
  }
  std::vector<Tri> triangles;
  for (std::uint32_t k = 1; k + 1 < n; ++k) triangles.push_back({0, k, k + 1});
  const Triangulation t = make_triangulation(points, triangles);
  BakeContext context;
  const Stopwatch watch;
  const CellMesh m = merge_cells(t, 0, 0, context);
  const double seconds = watch.seconds();
  EXPECT_LT(seconds, 1.0);
  ASSERT_EQ(m.cells.size(), 1u);
  EXPECT_EQ(m.cells[0].vertices.size(), n);
  EXPECT_NEAR(m.cells[0].area, navigable_area(t), 1e-9 * m.cells[0].area);
}

// ---------------------------------------------------------------------------
// combine_levels

TEST(CombineLevels, RenumbersAndKeepsLevels) {
  const Triangulation ground = grid_triangulation(5, GridOptions{});
  const Triangulation upper = star_triangulation(6, 40, true);
  const CellMesh a = merge(ground, 0, 0.0), b = merge(upper, 1, 3.2);
  for (const bool reversed : {false, true}) {
    SCOPED_TRACE(reversed ? "upper first" : "ground first");
    const CellMesh& first = reversed ? b : a;
    const CellMesh& second = reversed ? a : b;
    const CellMesh m = combine_levels({first, second});
    EXPECT_EQ(m.level_heights, (std::vector<double>{0.0, 3.2}));
    ASSERT_EQ(m.vertices.size(), first.vertices.size() + second.vertices.size());
    ASSERT_EQ(m.cells.size(), first.cells.size() + second.cells.size());
    ASSERT_EQ(m.portals.size(), first.portals.size() + second.portals.size());
    const auto cell_offset = static_cast<std::uint32_t>(first.cells.size());
    for (std::size_t k = 0; k < second.cells.size(); ++k) {
      const ConvexCell& c = m.cells[cell_offset + k];
      EXPECT_EQ(c.level, second.cells[k].level);
      EXPECT_EQ(polygon_of(m, c).vertices, polygon_of(second, second.cells[k]).vertices);
    }
    for (std::size_t p = 0; p < second.portals.size(); ++p) {
      const Portal& q = m.portals[first.portals.size() + p];
      EXPECT_EQ(q.cells[0], second.portals[p].cells[0] + cell_offset);
      EXPECT_EQ(m.vertices[q.a], second.vertices[second.portals[p].a]);
    }
    check_portals(m);
  }
  EXPECT_TRUE(combine_levels({}).cells.empty());
}

}  // namespace
}  // namespace throng::navmesh
