// Stages 2 and 3 of the bake (L&D 2004 §3.1, "2D map extraction"): the CDT of
// a level's obstacle segments, the flood from seeds, dropping the constraints
// that do not bound the flooded area and merging collinear consecutive ones.
#include "throng/navmesh/navigable_area.hpp"

#include "cdt.hpp"
#include "throng/core/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace throng::navmesh {

namespace {

using cdt::Cdt;
using cdt::Face_handle;

double triangle_area(const Triangulation& t, std::size_t f) {
  const Vec2& a = t.vertices[t.triangles[f][0]];
  const Vec2& b = t.vertices[t.triangles[f][1]];
  const Vec2& c = t.vertices[t.triangles[f][2]];
  return 0.5 * cross(b - a, c - a);
}

// Distance from a triangle's centroid to its nearest edge (2·area / (3·longest
// edge)). A region's seed is the centroid of the face maximising it, so that
// the seed stays inside when the merge moves walls by a centimetre.
double centroid_clearance(const Triangulation& t, std::size_t f) {
  double longest = 0;
  for (std::size_t i = 0; i < 3; ++i)
    longest = std::max(longest, (t.vertices[t.triangles[f][i]] - t.vertices[t.triangles[f][(i + 1) % 3]]).norm());
  return longest > 0 ? 2 * triangle_area(t, f) / (3 * longest) : 0;
}

Vec2 centroid(const Triangulation& t, std::size_t f) {
  return (t.vertices[t.triangles[f][0]] + t.vertices[t.triangles[f][1]] + t.vertices[t.triangles[f][2]]) / 3;
}

// A connected component of faces over free edges.
struct Region {
  double area = 0;
  std::size_t seed_face = 0;
  double seed_clearance = -1;
  bool has_sample = false;
};

struct Regions {
  std::vector<std::int32_t> of_face;
  std::vector<Region> list;
  const Region& at(std::int32_t r) const { return list[static_cast<std::size_t>(r)]; }
};

// Labels every face with its region, by a flood in face order over the
// canonical Triangulation, so that ids and seed faces are deterministic.
Regions label_regions(const Triangulation& t) {
  Regions regions;
  regions.of_face.assign(t.size(), -1);
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < t.size(); ++start) {
    if (regions.of_face[start] >= 0) continue;
    const auto id = static_cast<std::int32_t>(regions.list.size());
    Region region;
    regions.of_face[start] = id;
    stack.push_back(start);
    while (!stack.empty()) {
      const std::size_t f = stack.back();
      stack.pop_back();
      region.area += triangle_area(t, f);
      const double clearance = centroid_clearance(t, f);
      if (clearance > region.seed_clearance || (clearance == region.seed_clearance && f < region.seed_face)) {
        region.seed_clearance = clearance;
        region.seed_face = f;
      }
      for (std::size_t i = 0; i < 3; ++i) {
        const std::int32_t n = t.neighbours[f][i];
        if (t.constrained[f][i] || n == Triangulation::kNoNeighbour) continue;
        if (regions.of_face[static_cast<std::size_t>(n)] >= 0) continue;
        regions.of_face[static_cast<std::size_t>(n)] = id;
        stack.push_back(static_cast<std::size_t>(n));
      }
    }
    regions.list.push_back(region);
  }
  return regions;
}

std::int32_t region_of_face(const Regions& regions, Face_handle f) {
  return regions.of_face[static_cast<std::size_t>(f->info().index)];
}

bool seed_belongs_to_level(const Vec3& seed, const FloorLevel& level, const BakeParams& params) {
  return seed.z() >= level.min_height - params.step_height && seed.z() <= level.max_height + params.step_height &&
         level.bounds.contains(Vec2(seed.x(), seed.y()));
}

std::string describe(const Vec3& seed) {
  std::ostringstream s;
  s << "seed (" << seed.x() << ", " << seed.y() << ", " << seed.z() << ")";
  return s.str();
}

// The region of a user seed. A seed exactly on a wall or a corner takes the
// largest region touching it.
std::int32_t region_of_point(const Cdt& cdt, const Regions& regions, const Vec2& p) {
  if (cdt.dimension() < 2) return -1;
  Cdt::Locate_type type;
  int li = 0;
  const Face_handle f = cdt.locate(cdt::to_point(p), type, li);
  if (type == Cdt::OUTSIDE_CONVEX_HULL || type == Cdt::OUTSIDE_AFFINE_HULL) return -1;
  std::vector<Face_handle> candidates{f};
  if (type == Cdt::EDGE) candidates.push_back(f->neighbor(li));
  if (type == Cdt::VERTEX) {
    candidates.clear();
    auto fc = cdt.incident_faces(f->vertex(li)), done = fc;
    do candidates.push_back(fc);
    while (++fc != done);
  }
  std::int32_t best = -1;
  for (const Face_handle c : candidates) {
    if (cdt.is_infinite(c)) continue;
    const std::int32_t r = region_of_face(regions, c);
    if (best < 0 || regions.at(r).area > regions.at(best).area ||
        (regions.at(r).area == regions.at(best).area && r < best))
      best = r;
  }
  return best;
}

// Regions of the user's seeds that belong to this level (L&D 2004 §3.1: the
// flood starts from a user-selected cell). A seed in a region smaller than
// min_region_area is almost surely inside an obstacle: an InputError.
std::vector<std::int32_t> regions_of_user_seeds(const Cdt& cdt, const Regions& regions, const FloorLevel& level,
                                                const BakeParams& params) {
  std::vector<std::int32_t> chosen;
  for (const Vec3& seed : params.seeds) {
    if (!seed_belongs_to_level(seed, level, params)) continue;
    const std::int32_t r = region_of_point(cdt, regions, Vec2(seed.x(), seed.y()));
    if (r < 0) throw InputError(describe(seed) + " lies outside every obstacle outline of its level");
    const double area = regions.at(r).area;
    if (area < params.min_region_area) {
      std::ostringstream s;
      s << describe(seed) << " lies inside an obstacle or a closed region of " << area << " m2 (min_region_area is "
        << params.min_region_area << " m2)";
      throw InputError(s.str());
    }
    chosen.push_back(r);
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  return chosen;
}

// Automatic seeds: every region holding a floor sample, if it is large in
// absolute terms and relative to the largest such region, which drops roofs,
// furniture and the insides of buildings.
std::vector<std::int32_t> regions_of_samples(const Cdt& cdt, Regions& regions, const FloorLevel& level,
                                             const BakeParams& params) {
  if (cdt.dimension() < 2) return {};
  Face_handle hint;
  for (const Vec2& sample : level.samples) {
    Cdt::Locate_type type;
    int li = 0;
    const Face_handle f = cdt.locate(cdt::to_point(sample), type, li, hint);
    if (type != Cdt::FACE && type != Cdt::EDGE) continue;
    if (cdt.is_infinite(f)) continue;
    hint = f;
    // A sample exactly on a wall tells nothing about either side.
    if (type == Cdt::EDGE && f->is_constrained(li)) continue;
    regions.list[static_cast<std::size_t>(region_of_face(regions, f))].has_sample = true;
  }
  double largest = 0;
  for (const Region& r : regions.list)
    if (r.has_sample) largest = std::max(largest, r.area);
  std::vector<std::int32_t> chosen;
  for (std::size_t r = 0; r < regions.list.size(); ++r) {
    const Region& region = regions.list[r];
    if (region.has_sample && region.area >= params.min_region_area &&
        region.area >= params.min_region_fraction * largest)
      chosen.push_back(static_cast<std::int32_t>(r));
  }
  return chosen;
}

// --- Collinear merge (L&D 2004 §3.1: constraints "filtered in order to merge
// colinear segments, with a given threshold"). ---

// The kept constraints as a graph on the CDT's vertices.
struct WallGraph {
  std::vector<Vec2> points;
  std::vector<std::array<std::uint32_t, 2>> edges;
  std::vector<std::vector<std::uint32_t>> incident;  // edge ids per vertex

  std::uint32_t other(std::uint32_t edge, std::uint32_t vertex) const {
    return edges[edge][0] == vertex ? edges[edge][1] : edges[edge][0];
  }
  std::size_t degree(std::uint32_t vertex) const { return incident[vertex].size(); }
};

// Every constrained edge with a navigable face on at least one side; the
// others bound only obstacles and closed regions and are dropped. Read from
// the canonical Triangulation, each edge once, lower vertex first.
WallGraph kept_walls(const Triangulation& t) {
  WallGraph graph;
  graph.points = t.vertices;
  graph.incident.resize(graph.points.size());
  for (std::size_t f = 0; f < t.size(); ++f) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (!t.constrained[f][i] || !t.navigable[f]) continue;
      const std::int32_t n = t.neighbours[f][i];
      const bool n_navigable = n != Triangulation::kNoNeighbour && t.navigable[static_cast<std::size_t>(n)];
      if (n_navigable && static_cast<std::size_t>(n) < f) continue;  // a wall with floor on both sides, taken from n
      const std::uint32_t p = t.triangles[f][(i + 1) % 3], q = t.triangles[f][(i + 2) % 3];
      const auto id = static_cast<std::uint32_t>(graph.edges.size());
      graph.edges.push_back({std::min(p, q), std::max(p, q)});
      graph.incident[p].push_back(id);
      graph.incident[q].push_back(id);
    }
  }
  return graph;
}

bool turns_less_than(const Vec2& prev, const Vec2& mid, const Vec2& next, double max_angle_rad) {
  const Vec2 d1 = mid - prev, d2 = next - mid;
  return std::atan2(std::abs(cross(d1, d2)), d1.dot(d2)) < max_angle_rad;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

// Greedy along the polyline: a chord grows while each turn is below the
// angle threshold and every vertex it skips stays within the distance
// threshold of it.
void merge_polyline(const std::vector<Vec2>& pts, const BakeParams& params, std::vector<Segment2>& out) {
  const double max_angle = params.collinear_angle_deg * std::numbers::pi / 180;
  std::size_t start = 0;
  for (std::size_t j = 1; j < pts.size(); ++j) {
    if (j + 1 < pts.size() && turns_less_than(pts[j - 1], pts[j], pts[j + 1], max_angle)) {
      bool close = true;
      for (std::size_t m = start + 1; m <= j && close; ++m)
        close = distance_to_segment(pts[m], pts[start], pts[j + 1]) <= params.collinear_distance;
      if (close) continue;
    }
    out.push_back({pts[start], pts[j]});
    start = j;
  }
}

// Walks from `from` along `edge` through vertices of degree 2.
std::vector<std::uint32_t> walk_chain(const WallGraph& graph, std::uint32_t from, std::uint32_t edge,
                                      std::vector<std::uint8_t>& used) {
  std::vector<std::uint32_t> chain{from};
  std::uint32_t vertex = from;
  while (true) {
    used[edge] = 1;
    vertex = graph.other(edge, vertex);
    chain.push_back(vertex);
    if (vertex == from || graph.degree(vertex) != 2) break;
    const auto& inc = graph.incident[vertex];
    edge = inc[0] == edge ? inc[1] : inc[0];
    if (used[edge]) break;
  }
  return chain;
}

std::vector<Vec2> chain_points(const WallGraph& graph, const std::vector<std::uint32_t>& chain) {
  std::vector<Vec2> pts;
  pts.reserve(chain.size());
  for (const std::uint32_t v : chain) pts.push_back(graph.points[v]);
  return pts;
}

// A closed loop of degree-2 vertices starts at its first real corner, so
// that no straight side is cut where the walk happened to begin.
std::vector<Vec2> rotate_loop_to_corner(std::vector<Vec2> loop, double max_angle_rad) {
  loop.pop_back();  // the closing repeat of loop[0]
  const std::size_t n = loop.size();
  std::size_t corner = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!turns_less_than(loop[(i + n - 1) % n], loop[i], loop[(i + 1) % n], max_angle_rad)) {
      corner = i;
      break;
    }
  std::rotate(loop.begin(), loop.begin() + static_cast<std::ptrdiff_t>(corner), loop.end());
  loop.push_back(loop.front());
  return loop;
}

std::vector<Segment2> merge_collinear(const WallGraph& graph, const BakeParams& params) {
  std::vector<Segment2> out;
  std::vector<std::uint8_t> used(graph.edges.size(), 0);
  // Open chains first: from every vertex where a chain must end.
  for (std::uint32_t v = 0; v < graph.points.size(); ++v) {
    if (graph.degree(v) == 2) continue;
    for (const std::uint32_t e : graph.incident[v])
      if (!used[e]) merge_polyline(chain_points(graph, walk_chain(graph, v, e, used)), params, out);
  }
  // What is left are closed loops (building outlines, pillars).
  const double max_angle = params.collinear_angle_deg * std::numbers::pi / 180;
  for (std::uint32_t e = 0; e < graph.edges.size(); ++e) {
    if (used[e]) continue;
    const auto loop = chain_points(graph, walk_chain(graph, graph.edges[e][0], e, used));
    merge_polyline(rotate_loop_to_corner(loop, max_angle), params, out);
  }
  return out;
}

}  // namespace

NavigableArea extract_navigable_area(const FloorLevel& level, const BakeParams& params, BakeContext& context) {
  StageTimer timer(context, "cdt");
  const bool user_seeds = !params.seeds.empty();
  if (user_seeds && std::none_of(params.seeds.begin(), params.seeds.end(),
                                 [&](const Vec3& s) { return seed_belongs_to_level(s, level, params); }))
    return {};  // every seed belongs to another level

  Cdt cdt;
  cdt::insert_segments(cdt, level.obstacles);
  NavigableArea area;
  area.cdt = cdt::to_triangulation(cdt);
  Regions regions = label_regions(area.cdt);
  const std::vector<std::int32_t> chosen =
      user_seeds ? regions_of_user_seeds(cdt, regions, level, params) : regions_of_samples(cdt, regions, level, params);

  std::vector<std::uint8_t> kept(regions.list.size(), 0);
  for (const std::int32_t r : chosen) {
    kept[static_cast<std::size_t>(r)] = 1;
    area.seeds.push_back(centroid(area.cdt, regions.at(r).seed_face));
  }
  for (std::size_t f = 0; f < area.cdt.size(); ++f) {
    area.cdt.navigable[f] = kept[static_cast<std::size_t>(regions.of_face[f])];
    if (area.cdt.navigable[f]) area.area_m2 += triangle_area(area.cdt, f);
  }
  area.boundary = merge_collinear(kept_walls(area.cdt), params);

  context.add_count("obstacle_segments", static_cast<double>(level.obstacles.size()));
  context.add_count("navigable_regions", static_cast<double>(chosen.size()));
  context.add_count("boundary_segments", static_cast<double>(area.boundary.size()));
  context.add_count("navigable_area_m2", area.area_m2);
  return area;
}

}  // namespace throng::navmesh
