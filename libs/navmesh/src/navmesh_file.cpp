// The .navmesh format, version 1. Layout (little-endian):
//   magic "THRNGNAV" | u32 version | u32 reserved (0) | u64 payload bytes | u64 payload FNV-1a | payload
// The payload holds, in order: bake parameters, source (hash, name), counts,
// per-level stages, cells, abstraction tree, roadmap. Every vector is a u64
// length followed by its elements. Nothing depends on memory layout or on
// the host: the same NavMesh always gives the same bytes.
#include "throng/navmesh/navmesh_file.hpp"

#include "throng/core/error.hpp"
#include "throng/core/hash.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <string_view>

namespace throng::navmesh {

namespace {

constexpr std::string_view magic = "THRNGNAV";
constexpr std::size_t header_bytes = 8 + 4 + 4 + 8 + 8;
static_assert(std::endian::native == std::endian::little, "the .navmesh writer assumes a little-endian host");

class Writer {
 public:
  template <typename T>
  void pod(T value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void u8(std::uint8_t v) { pod(v); }
  void u32(std::uint32_t v) { pod(v); }
  void i32(std::int32_t v) { pod(v); }
  void u64(std::uint64_t v) { pod(v); }
  void f64(double v) { pod(v); }
  void size(std::size_t n) { u64(n); }
  void vec2(const Vec2& v) { f64(v.x()), f64(v.y()); }
  void vec3(const Vec3& v) { f64(v.x()), f64(v.y()), f64(v.z()); }
  void str(const std::string& s) {
    size(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  template <typename T, typename F>
  void list(const std::vector<T>& items, F each) {
    size(items.size());
    for (const T& item : items) each(item);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(std::string_view bytes, const std::filesystem::path& path) : bytes_(bytes), path_(path) {}

  template <typename T>
  T pod() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::uint8_t u8() { return pod<std::uint8_t>(); }
  std::uint32_t u32() { return pod<std::uint32_t>(); }
  std::int32_t i32() { return pod<std::int32_t>(); }
  std::uint64_t u64() { return pod<std::uint64_t>(); }
  double f64() { return pod<double>(); }
  Vec2 vec2() {
    const double x = f64();
    return {x, f64()};
  }
  Vec3 vec3() {
    const double x = f64(), y = f64();
    return {x, y, f64()};
  }
  // A count of items, each at least `min_item_bytes` long: checked against
  // what is left, so a corrupt length cannot make us allocate gigabytes.
  std::size_t size(std::size_t min_item_bytes = 1) {
    const std::uint64_t n = u64();
    if (min_item_bytes > 0 && n > (bytes_.size() - at_) / min_item_bytes) corrupt("a length runs past the end");
    return static_cast<std::size_t>(n);
  }
  std::string str() {
    const std::size_t n = size();
    std::string s(bytes_.substr(at_, n));
    at_ += n;
    return s;
  }
  template <typename T, typename F>
  std::vector<T> list(std::size_t min_item_bytes, F each) {
    const std::size_t n = size(min_item_bytes);
    std::vector<T> items;
    items.reserve(n);
    for (std::size_t i = 0; i < n; ++i) items.push_back(each());
    return items;
  }
  bool done() const { return at_ == bytes_.size(); }
  [[noreturn]] void corrupt(const std::string& why) const {
    throw InputError(path_, "corrupted .navmesh file: " + why);
  }

 private:
  void need(std::size_t n) const {
    if (bytes_.size() - at_ < n) corrupt("unexpected end of data");
  }
  std::string_view bytes_;
  const std::filesystem::path& path_;
  std::size_t at_ = 0;
};

// ---- writing -------------------------------------------------------------

void write_params(Writer& w, const BakeParams& p) {
  w.f64(p.step_height), w.f64(p.head_height), w.f64(p.max_slope_deg), w.f64(p.cell_size);
  w.list(p.seeds, [&](const Vec3& s) { w.vec3(s); });
  w.f64(p.min_region_area), w.f64(p.min_region_fraction), w.f64(p.collinear_angle_deg), w.f64(p.collinear_distance);
  w.i32(p.key_points), w.f64(p.agent_radius), w.i32(p.max_node_boundary_keys);
}

void write_triangulation(Writer& w, const Triangulation& t) {
  w.list(t.vertices, [&](const Vec2& v) { w.vec2(v); });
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

void write_cells(Writer& w, const CellMesh& m) {
  w.list(m.vertices, [&](const Vec2& v) { w.vec2(v); });
  w.list(m.level_heights, [&](double h) { w.f64(h); });
  w.list(m.cells, [&](const ConvexCell& c) {
    w.list(c.vertices, [&](std::uint32_t v) { w.u32(v); });
    w.list(c.edge_portal, [&](std::int32_t p) { w.i32(p); });
    w.u32(c.level), w.f64(c.area);
  });
  w.list(m.portals, [&](const Portal& p) { w.u32(p.a), w.u32(p.b), w.u32(p.cells[0]), w.u32(p.cells[1]), w.f64(p.width); });
}

void write_tree(Writer& w, const AbstractionTree& t) {
  w.u32(t.leaf_count), w.u32(t.root), w.u32(t.depth);
  w.list(t.nodes, [&](const AbstractNode& n) {
    w.list(n.children, [&](std::uint32_t c) { w.u32(c); });
    w.u32(n.parent), w.u32(n.height);
    w.list(n.boundary_portals, [&](std::uint32_t p) { w.u32(p); });
  });
}

void write_roadmap(Writer& w, const Roadmap& r) {
  w.u32(r.keys_per_portal);
  w.list(r.key_points, [&](const KeyPoint& k) { w.vec2(k.position), w.u32(k.portal); });
  w.list(r.paths, [&](const RoadmapPath& p) {
    w.u32(p.from), w.u32(p.to), w.f64(p.length), w.u32(p.first_part), w.u32(p.part_count);
  });
  w.list(r.parts, [&](const PathRef& p) { w.u32(p.node), w.u32(p.path), w.u8(p.reversed ? 1 : 0); });
  w.list(r.node_first_path, [&](std::uint32_t f) { w.u32(f); });
  w.list(r.node_has_paths, [&](std::uint8_t h) { w.u8(h); });
}

std::string payload_of(const NavMesh& n) {
  Writer w;
  write_params(w, n.params);
  w.u64(n.source_hash);
  w.str(n.source_name);
  w.size(n.counts.size());
  for (const auto& [name, value] : n.counts) w.str(name), w.f64(value);
  w.list(n.levels, [&](const LevelStages& l) {
    w.f64(l.height), w.f64(l.navigable_area_m2);
    w.list(l.obstacles, [&](const Segment2& s) { w.vec2(s.a), w.vec2(s.b); });
    write_triangulation(w, l.cdt);
    write_triangulation(w, l.refined);
  });
  write_cells(w, n.cells);
  write_tree(w, n.tree);
  write_roadmap(w, n.roadmap);
  return w.bytes();
}

// ---- reading -------------------------------------------------------------

BakeParams read_params(Reader& r) {
  BakeParams p;
  p.step_height = r.f64(), p.head_height = r.f64(), p.max_slope_deg = r.f64(), p.cell_size = r.f64();
  p.seeds = r.list<Vec3>(24, [&] { return r.vec3(); });
  p.min_region_area = r.f64(), p.min_region_fraction = r.f64();
  p.collinear_angle_deg = r.f64(), p.collinear_distance = r.f64();
  p.key_points = r.i32(), p.agent_radius = r.f64(), p.max_node_boundary_keys = r.i32();
  return p;
}

Triangulation read_triangulation(Reader& r) {
  Triangulation t;
  t.vertices = r.list<Vec2>(16, [&] { return r.vec2(); });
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
    r.corrupt("triangulation arrays disagree in length");
  for (std::size_t f = 0; f < n; ++f)
    for (int k = 0; k < 3; ++k) {
      if (t.triangles[f][k] >= t.vertices.size()) r.corrupt("a triangle refers to a missing vertex");
      const std::int32_t nb = t.neighbours[f][k];
      if (nb != Triangulation::no_neighbour && (nb < 0 || static_cast<std::size_t>(nb) >= n))
        r.corrupt("a triangle refers to a missing neighbour");
    }
  return t;
}

CellMesh read_cells(Reader& r) {
  CellMesh m;
  m.vertices = r.list<Vec2>(16, [&] { return r.vec2(); });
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
    if (c.vertices.size() < 3 || c.edge_portal.size() != c.vertices.size()) r.corrupt("a cell has a broken loop");
    for (auto v : c.vertices)
      if (v >= m.vertices.size()) r.corrupt("a cell refers to a missing vertex");
    for (auto p : c.edge_portal)
      if (p != CellMesh::no_portal && (p < 0 || static_cast<std::size_t>(p) >= m.portals.size()))
        r.corrupt("a cell refers to a missing portal");
    if (c.level >= m.level_heights.size()) r.corrupt("a cell refers to a missing level");
  }
  for (const Portal& p : m.portals)
    if (p.a >= m.vertices.size() || p.b >= m.vertices.size() || p.cells[0] >= m.cells.size() ||
        p.cells[1] >= m.cells.size())
      r.corrupt("a portal refers to a missing vertex or cell");
  return m;
}

AbstractionTree read_tree(Reader& r, const CellMesh& cells) {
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
  if (t.leaf_count != cells.cells.size() || t.leaf_count > n) r.corrupt("the tree does not match the cells");
  if (n > 0 && t.root >= n) r.corrupt("the tree's root is missing");
  // Children always come before their parents (the bake numbers them so):
  // checking it rules out cycles, which would make every walk up or down loop.
  for (std::size_t i = 0; i < n; ++i) {
    const AbstractNode& node = t.nodes[i];
    if (node.parent != AbstractNode::none && (node.parent >= n || node.parent <= i))
      r.corrupt("a tree node has a missing or misplaced parent");
    for (auto c : node.children)
      if (c >= i) r.corrupt("a tree node has a missing or misplaced child");
    for (auto p : node.boundary_portals)
      if (p >= cells.portals.size()) r.corrupt("a tree node refers to a missing portal");
  }
  return t;
}

Roadmap read_roadmap(Reader& r, const CellMesh& cells, const AbstractionTree& tree) {
  Roadmap m;
  m.keys_per_portal = r.u32();
  m.key_points = r.list<KeyPoint>(20, [&] {
    KeyPoint k;
    k.position = r.vec2(), k.portal = r.u32();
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
    r.corrupt("the roadmap's key points do not match the portals");
  for (std::size_t i = 0; i < m.key_points.size(); ++i)
    if (m.key_points[i].portal != i / m.keys_per_portal) r.corrupt("a key point is filed under the wrong portal");
  for (const RoadmapPath& p : m.paths)
    if (p.from >= m.key_points.size() || p.to >= m.key_points.size() ||
        static_cast<std::uint64_t>(p.first_part) + p.part_count > m.parts.size())
      r.corrupt("a roadmap path refers to missing key points or parts");
  for (const PathRef& p : m.parts)
    if (p.node >= tree.nodes.size() || p.path >= m.paths.size()) r.corrupt("a path part refers to a missing path");
  if (m.node_first_path.size() != tree.nodes.size() + 1 || m.node_has_paths.size() != tree.nodes.size())
    r.corrupt("the roadmap does not match the tree");
  for (std::size_t i = 0; i + 1 < m.node_first_path.size(); ++i)
    if (m.node_first_path[i] > m.node_first_path[i + 1]) r.corrupt("the roadmap's path ranges are out of order");
  if (m.node_first_path.back() != m.paths.size()) r.corrupt("the roadmap's path ranges do not cover its paths");
  // A path is made of its own node's children's paths: referring to a node
  // at or above it would make expanding it loop.
  for (std::uint32_t node = 0; node + 1 < m.node_first_path.size(); ++node)
    for (std::uint32_t path = m.node_first_path[node]; path < m.node_first_path[node + 1]; ++path)
      for (std::uint32_t k = 0; k < m.paths[path].part_count; ++k)
        if (m.parts[m.paths[path].first_part + k].node >= node) r.corrupt("a path part refers to a node not below it");
  return m;
}

NavMesh parse_payload(Reader& r) {
  NavMesh n;
  n.params = read_params(r);
  n.source_hash = r.u64();
  n.source_name = r.str();
  const std::size_t counts = r.size(16);
  for (std::size_t i = 0; i < counts; ++i) {
    std::string name = r.str();
    n.counts[name] = r.f64();
  }
  n.levels = r.list<LevelStages>(16, [&] {
    LevelStages l;
    l.height = r.f64(), l.navigable_area_m2 = r.f64();
    l.obstacles = r.list<Segment2>(32, [&] {
      Segment2 s;
      s.a = r.vec2(), s.b = r.vec2();
      return s;
    });
    l.cdt = read_triangulation(r);
    l.refined = read_triangulation(r);
    return l;
  });
  n.cells = read_cells(r);
  n.tree = read_tree(r, n.cells);
  n.roadmap = read_roadmap(r, n.cells, n.tree);
  if (!r.done()) r.corrupt("unexpected bytes after the roadmap");
  return n;
}

std::string read_all(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not a .navmesh file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "cannot open file for reading");
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return bytes;
}

template <typename T>
T header_field(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}

}  // namespace

void write_navmesh(const NavMesh& navmesh, const std::filesystem::path& path) {
  const std::string payload = payload_of(navmesh);
  Hasher hasher;
  hasher.add(payload.data(), payload.size());
  Writer header;
  for (char c : magic) header.u8(static_cast<std::uint8_t>(c));
  header.u32(navmesh_format_version);
  header.u32(0);
  header.u64(payload.size());
  header.u64(hasher.value());
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw InputError(path, "cannot create file");
  f.write(header.bytes().data(), static_cast<std::streamsize>(header.bytes().size()));
  f.write(payload.data(), static_cast<std::streamsize>(payload.size()));
  f.flush();
  if (!f) throw InputError(path, "cannot write file (disk full?)");
}

bool is_navmesh_file(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  char head[8] = {};
  return f.read(head, sizeof head) && std::string_view(head, sizeof head) == magic;
}

NavMesh read_navmesh(const std::filesystem::path& path) {
  const std::string bytes = read_all(path);
  if (bytes.size() < magic.size() || std::string_view(bytes).substr(0, magic.size()) != magic)
    throw InputError(path, "not a Throng .navmesh file (wrong magic number)");
  if (bytes.size() < header_bytes) throw InputError(path, "truncated .navmesh file (incomplete header)");
  const auto version = header_field<std::uint32_t>(bytes, 8);
  if (version != navmesh_format_version)
    throw InputError(path, ".navmesh format version " + std::to_string(version) + ", but this Throng reads version " +
                               std::to_string(navmesh_format_version) + ": bake the model again");
  const auto payload_bytes = header_field<std::uint64_t>(bytes, 16);
  const auto checksum = header_field<std::uint64_t>(bytes, 24);
  const std::size_t have = bytes.size() - header_bytes;
  if (payload_bytes > have)
    throw InputError(path, "truncated .navmesh file (" + std::to_string(have) + " of " +
                               std::to_string(payload_bytes) + " payload bytes)");
  if (payload_bytes < have) throw InputError(path, "corrupted .navmesh file: unexpected bytes after the payload");
  const std::string_view payload = std::string_view(bytes).substr(header_bytes);
  Hasher hasher;
  hasher.add(payload.data(), payload.size());
  if (hasher.value() != checksum) throw InputError(path, "corrupted .navmesh file (checksum mismatch)");
  Reader reader(payload, path);
  return parse_payload(reader);
}

}  // namespace throng::navmesh
