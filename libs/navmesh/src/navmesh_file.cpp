// The .navmesh format, version 1. Layout (little-endian):
//   magic "THRNGNAV" | u32 version | u32 reserved (0) | u64 payload bytes | u64 payload FNV-1a | payload
// The payload holds, in order: bake parameters, source (hash, name), counts,
// per-level stages, cells, abstraction tree, roadmap. Every vector is a u64
// length followed by its elements. Nothing depends on memory layout or on
// the host: the same NavMesh always gives the same bytes.
#include "throng/navmesh/navmesh_file.hpp"

#include "throng/core/binary_io.hpp"
#include "throng/core/error.hpp"
#include "throng/core/hash.hpp"

#include <fstream>
#include <string_view>

namespace throng::navmesh {

namespace {

constexpr std::string_view kMagic = "THRNGNAV";
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8 + 8;
// Far above any bake so far (a few MB), low enough that a stray huge file is
// refused instead of filling the memory.
constexpr std::uint64_t kMaxFileBytes = std::uint64_t{2} << 30;

// The Vec2 and Vec3 of the format: their coordinates as f64, in order.
void put_vec2(BinaryWriter& w, const Vec2& v) { w.f64(v.x()), w.f64(v.y()); }
void put_vec3(BinaryWriter& w, const Vec3& v) { w.f64(v.x()), w.f64(v.y()), w.f64(v.z()); }
Vec2 get_vec2(BinaryReader& r) {
  const double x = r.f64();
  return {x, r.f64()};
}
Vec3 get_vec3(BinaryReader& r) {
  const double x = r.f64(), y = r.f64();
  return {x, y, r.f64()};
}

// ---- writing -------------------------------------------------------------

void write_params(BinaryWriter& w, const BakeParams& p) {
  w.f64(p.step_height), w.f64(p.head_height), w.f64(p.max_slope_deg), w.f64(p.cell_size);
  w.list(p.seeds, [&](const Vec3& s) { put_vec3(w, s); });
  w.f64(p.min_region_area), w.f64(p.min_region_fraction), w.f64(p.collinear_angle_deg), w.f64(p.collinear_distance);
  w.i32(p.key_points), w.f64(p.agent_radius), w.i32(p.max_node_boundary_keys);
}

void write_triangulation(BinaryWriter& w, const Triangulation& t) {
  w.list(t.vertices, [&](const Vec2& v) { put_vec2(w, v); });
  w.list(t.vertex_generated, [&](std::uint8_t g) { w.u8(g); });
  w.list(t.triangles, [&](const auto& tri) {
    for (auto i : tri) w.u32(i);
  });
  w.list(t.neighbours, [&](const auto& n) {
    for (auto i : n) w.i32(i);
  });
  w.list(t.constrained, [&](const auto& c) {
    for (auto i : c) w.u8(i);
  });
  w.list(t.navigable, [&](std::uint8_t n) { w.u8(n); });
}

void write_cells(BinaryWriter& w, const CellMesh& m) {
  w.list(m.vertices, [&](const Vec2& v) { put_vec2(w, v); });
  w.list(m.level_heights, [&](double h) { w.f64(h); });
  w.list(m.cells, [&](const ConvexCell& c) {
    w.list(c.vertices, [&](std::uint32_t v) { w.u32(v); });
    w.list(c.edge_portal, [&](std::int32_t p) { w.i32(p); });
    w.u32(c.level), w.f64(c.area);
  });
  w.list(m.portals,
         [&](const Portal& p) { w.u32(p.a), w.u32(p.b), w.u32(p.cells[0]), w.u32(p.cells[1]), w.f64(p.width); });
}

void write_tree(BinaryWriter& w, const AbstractionTree& t) {
  w.u32(t.leaf_count), w.u32(t.root), w.u32(t.depth);
  w.list(t.nodes, [&](const AbstractNode& n) {
    w.list(n.children, [&](std::uint32_t c) { w.u32(c); });
    w.u32(n.parent), w.u32(n.height);
    w.list(n.boundary_portals, [&](std::uint32_t p) { w.u32(p); });
  });
}

void write_roadmap(BinaryWriter& w, const Roadmap& r) {
  w.u32(r.keys_per_portal);
  w.list(r.key_points, [&](const KeyPoint& k) { put_vec2(w, k.position), w.u32(k.portal); });
  w.list(r.paths, [&](const RoadmapPath& p) {
    w.u32(p.from), w.u32(p.to), w.f64(p.length), w.u32(p.first_part), w.u32(p.part_count);
  });
  w.list(r.parts, [&](const PathRef& p) { w.u32(p.node), w.u32(p.path), w.u8(p.reversed ? 1 : 0); });
  w.list(r.node_first_path, [&](std::uint32_t f) { w.u32(f); });
  w.list(r.node_has_paths, [&](std::uint8_t h) { w.u8(h); });
}

BinaryWriter payload_of(const NavMesh& n) {
  BinaryWriter w;
  write_params(w, n.params);
  w.u64(n.source_hash);
  w.string(n.source_name);
  w.list(n.counts, [&](const auto& count) { w.string(count.first), w.f64(count.second); });
  w.list(n.levels, [&](const LevelStages& l) {
    w.f64(l.height), w.f64(l.navigable_area_m2);
    w.list(l.obstacles, [&](const Segment2& s) { put_vec2(w, s.a), put_vec2(w, s.b); });
    write_triangulation(w, l.cdt);
    write_triangulation(w, l.refined);
  });
  write_cells(w, n.cells);
  write_tree(w, n.tree);
  write_roadmap(w, n.roadmap);
  return w;
}

// ---- reading -------------------------------------------------------------

BakeParams read_params(BinaryReader& r) {
  BakeParams p;
  p.step_height = r.f64(), p.head_height = r.f64(), p.max_slope_deg = r.f64(), p.cell_size = r.f64();
  p.seeds = r.list<Vec3>(24, [&] { return get_vec3(r); });
  p.min_region_area = r.f64(), p.min_region_fraction = r.f64();
  p.collinear_angle_deg = r.f64(), p.collinear_distance = r.f64();
  p.key_points = r.i32(), p.agent_radius = r.f64(), p.max_node_boundary_keys = r.i32();
  return p;
}

Triangulation read_triangulation(BinaryReader& r) {
  Triangulation t;
  t.vertices = r.list<Vec2>(16, [&] { return get_vec2(r); });
  t.vertex_generated = r.list<std::uint8_t>(1, [&] { return r.u8(); });
  t.triangles = r.list<std::array<std::uint32_t, 3>>(12, [&] {
    std::array<std::uint32_t, 3> a{};
    for (auto& i : a) i = r.u32();
    return a;
  });
  t.neighbours = r.list<std::array<std::int32_t, 3>>(12, [&] {
    std::array<std::int32_t, 3> a{};
    for (auto& i : a) i = r.i32();
    return a;
  });
  t.constrained = r.list<std::array<std::uint8_t, 3>>(3, [&] {
    std::array<std::uint8_t, 3> a{};
    for (auto& i : a) i = r.u8();
    return a;
  });
  t.navigable = r.list<std::uint8_t>(1, [&] { return r.u8(); });
  const std::size_t n = t.triangles.size();
  if (t.vertex_generated.size() != t.vertices.size() || t.neighbours.size() != n || t.constrained.size() != n ||
      t.navigable.size() != n)
    r.fail("triangulation arrays disagree in length");
  for (std::size_t f = 0; f < n; ++f)
    for (int k = 0; k < 3; ++k) {
      if (t.triangles[f][k] >= t.vertices.size()) r.fail("a triangle refers to a missing vertex");
      const std::int32_t nb = t.neighbours[f][k];
      if (nb != Triangulation::kNoNeighbour && (nb < 0 || static_cast<std::size_t>(nb) >= n))
        r.fail("a triangle refers to a missing neighbour");
    }
  return t;
}

CellMesh read_cells(BinaryReader& r) {
  CellMesh m;
  m.vertices = r.list<Vec2>(16, [&] { return get_vec2(r); });
  m.level_heights = r.list<double>(8, [&] { return r.f64(); });
  m.cells = r.list<ConvexCell>(28, [&] {
    ConvexCell c;
    c.vertices = r.list<std::uint32_t>(4, [&] { return r.u32(); });
    c.edge_portal = r.list<std::int32_t>(4, [&] { return r.i32(); });
    c.level = r.u32(), c.area = r.f64();
    return c;
  });
  m.portals = r.list<Portal>(24, [&] {
    Portal p;
    p.a = r.u32(), p.b = r.u32(), p.cells[0] = r.u32(), p.cells[1] = r.u32(), p.width = r.f64();
    return p;
  });
  for (const ConvexCell& c : m.cells) {
    if (c.vertices.size() < 3 || c.edge_portal.size() != c.vertices.size()) r.fail("a cell has a broken loop");
    for (auto v : c.vertices)
      if (v >= m.vertices.size()) r.fail("a cell refers to a missing vertex");
    for (auto p : c.edge_portal)
      if (p != CellMesh::kNoPortal && (p < 0 || static_cast<std::size_t>(p) >= m.portals.size()))
        r.fail("a cell refers to a missing portal");
    if (c.level >= m.level_heights.size()) r.fail("a cell refers to a missing level");
  }
  for (const Portal& p : m.portals)
    if (p.a >= m.vertices.size() || p.b >= m.vertices.size() || p.cells[0] >= m.cells.size() ||
        p.cells[1] >= m.cells.size())
      r.fail("a portal refers to a missing vertex or cell");
  return m;
}

AbstractionTree read_tree(BinaryReader& r, const CellMesh& cells) {
  AbstractionTree t;
  t.leaf_count = r.u32(), t.root = r.u32(), t.depth = r.u32();
  t.nodes = r.list<AbstractNode>(32, [&] {
    AbstractNode n;
    n.children = r.list<std::uint32_t>(4, [&] { return r.u32(); });
    n.parent = r.u32(), n.height = r.u32();
    n.boundary_portals = r.list<std::uint32_t>(4, [&] { return r.u32(); });
    return n;
  });
  const std::size_t n = t.nodes.size();
  if (t.leaf_count != cells.cells.size() || t.leaf_count > n) r.fail("the tree does not match the cells");
  if (n > 0 && t.root >= n) r.fail("the tree's root is missing");
  // Children always come before their parents (the bake numbers them so):
  // checking it rules out cycles, which would make every walk up or down loop.
  for (std::size_t i = 0; i < n; ++i) {
    const AbstractNode& node = t.nodes[i];
    if (node.parent != AbstractNode::kNone && (node.parent >= n || node.parent <= i))
      r.fail("a tree node has a missing or misplaced parent");
    for (auto c : node.children)
      if (c >= i) r.fail("a tree node has a missing or misplaced child");
    for (auto p : node.boundary_portals)
      if (p >= cells.portals.size()) r.fail("a tree node refers to a missing portal");
  }
  return t;
}

Roadmap read_roadmap(BinaryReader& r, const CellMesh& cells, const AbstractionTree& tree) {
  Roadmap m;
  m.keys_per_portal = r.u32();
  m.key_points = r.list<KeyPoint>(20, [&] {
    KeyPoint k;
    k.position = get_vec2(r), k.portal = r.u32();
    return k;
  });
  m.paths = r.list<RoadmapPath>(24, [&] {
    RoadmapPath p;
    p.from = r.u32(), p.to = r.u32(), p.length = r.f64(), p.first_part = r.u32(), p.part_count = r.u32();
    return p;
  });
  m.parts = r.list<PathRef>(9, [&] {
    PathRef p;
    p.node = r.u32(), p.path = r.u32(), p.reversed = r.u8() != 0;
    return p;
  });
  m.node_first_path = r.list<std::uint32_t>(4, [&] { return r.u32(); });
  m.node_has_paths = r.list<std::uint8_t>(1, [&] { return r.u8(); });
  if (m.keys_per_portal < 1 || m.key_points.size() != cells.portals.size() * m.keys_per_portal)
    r.fail("the roadmap's key points do not match the portals");
  for (std::size_t i = 0; i < m.key_points.size(); ++i)
    if (m.key_points[i].portal != i / m.keys_per_portal) r.fail("a key point is filed under the wrong portal");
  for (const RoadmapPath& p : m.paths)
    if (p.from >= m.key_points.size() || p.to >= m.key_points.size() ||
        static_cast<std::uint64_t>(p.first_part) + p.part_count > m.parts.size())
      r.fail("a roadmap path refers to missing key points or parts");
  for (const PathRef& p : m.parts)
    if (p.node >= tree.nodes.size() || p.path >= m.paths.size()) r.fail("a path part refers to a missing path");
  if (m.node_first_path.size() != tree.nodes.size() + 1 || m.node_has_paths.size() != tree.nodes.size())
    r.fail("the roadmap does not match the tree");
  for (std::size_t i = 0; i + 1 < m.node_first_path.size(); ++i)
    if (m.node_first_path[i] > m.node_first_path[i + 1]) r.fail("the roadmap's path ranges are out of order");
  if (m.node_first_path.back() != m.paths.size()) r.fail("the roadmap's path ranges do not cover its paths");
  // A path is made of its own node's children's paths: referring to a node
  // at or above it would make expanding it loop.
  for (std::uint32_t node = 0; node + 1 < m.node_first_path.size(); ++node)
    for (std::uint32_t path = m.node_first_path[node]; path < m.node_first_path[node + 1]; ++path)
      for (std::uint32_t k = 0; k < m.paths[path].part_count; ++k)
        if (m.parts[m.paths[path].first_part + k].node >= node) r.fail("a path part refers to a node not below it");
  return m;
}

NavMesh parse_payload(BinaryReader& r) {
  NavMesh n;
  n.params = read_params(r);
  n.source_hash = r.u64();
  n.source_name = r.string();
  const std::size_t counts = r.count(16);
  for (std::size_t i = 0; i < counts; ++i) {
    std::string name = r.string();
    n.counts[name] = r.f64();
  }
  n.levels = r.list<LevelStages>(16, [&] {
    LevelStages l;
    l.height = r.f64(), l.navigable_area_m2 = r.f64();
    l.obstacles = r.list<Segment2>(32, [&] {
      Segment2 s;
      s.a = get_vec2(r), s.b = get_vec2(r);
      return s;
    });
    l.cdt = read_triangulation(r);
    l.refined = read_triangulation(r);
    return l;
  });
  n.cells = read_cells(r);
  n.tree = read_tree(r, n.cells);
  n.roadmap = read_roadmap(r, n.cells, n.tree);
  if (!r.at_end()) r.fail("unexpected bytes after the roadmap");
  return n;
}

struct Header {
  std::uint32_t version = 0;
  std::uint64_t payload_bytes = 0;
  std::uint64_t checksum = 0;
};

Header read_header(std::string_view bytes, const std::filesystem::path& path) {
  if (bytes.substr(0, kMagic.size()) != kMagic)
    throw InputError(path, "not a Throng .navmesh file (wrong magic number)");
  if (bytes.size() < kHeaderBytes) throw InputError(path, "truncated .navmesh file (incomplete header)");
  BinaryReader r(bytes.substr(0, kHeaderBytes), path, "truncated .navmesh file", "header");
  r.skip(kMagic.size());
  Header h;
  h.version = r.u32();
  r.skip(4);  // reserved
  h.payload_bytes = r.u64();
  h.checksum = r.u64();
  return h;
}

}  // namespace

void write_navmesh(const NavMesh& navmesh, const std::filesystem::path& path) {
  const BinaryWriter payload = payload_of(navmesh);
  Hasher hasher;
  hasher.add(payload.buffer().data(), payload.size());
  BinaryWriter header;
  header.bytes(kMagic);
  header.u32(kNavmeshFormatVersion);
  header.u32(0);
  header.u64(payload.size());
  header.u64(hasher.value());
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw InputError(path, "cannot create file");
  header.write_to(f);
  payload.write_to(f);
  f.flush();
  if (!f) throw InputError(path, "cannot write file (disk full?)");
}

bool is_navmesh_file(const std::filesystem::path& path) {
  // Only a regular file: opening a pipe could block.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream f(path, std::ios::binary);
  char head[kMagic.size()] = {};
  return f.read(head, sizeof head) && std::string_view(head, sizeof head) == kMagic;
}

NavMesh read_navmesh(const std::filesystem::path& path) {
  const std::string bytes = read_file_bytes(path, kMaxFileBytes);
  const Header h = read_header(bytes, path);
  if (h.version != kNavmeshFormatVersion)
    throw InputError(path, ".navmesh format version " + std::to_string(h.version) + ", but this Throng reads version " +
                               std::to_string(kNavmeshFormatVersion) + ": bake the model again");
  const std::size_t have = bytes.size() - kHeaderBytes;
  if (h.payload_bytes > have)
    throw InputError(path, "truncated .navmesh file (" + std::to_string(have) + " of " +
                               std::to_string(h.payload_bytes) + " payload bytes)");
  if (h.payload_bytes < have) throw InputError(path, "corrupted .navmesh file: unexpected bytes after the payload");
  const std::string_view payload = std::string_view(bytes).substr(kHeaderBytes);
  Hasher hasher;
  hasher.add(payload.data(), payload.size());
  if (hasher.value() != h.checksum) throw InputError(path, "corrupted .navmesh file (checksum mismatch)");
  BinaryReader reader(payload, path, "corrupted .navmesh file", "payload");
  return parse_payload(reader);
}

}  // namespace throng::navmesh
