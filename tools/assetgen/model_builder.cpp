#include "model_builder.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace throng::assetgen {

namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

double cross(P2 o, P2 a, P2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

double signed_area(std::span<const P2> poly) {
  double a = 0;
  for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
    const P2 p = poly[i], q = poly[(i + 1) % n];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

bool point_in_triangle(P2 p, P2 a, P2 b, P2 c) {
  return cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
}

void append_le(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

}  // namespace

// xoshiro256**, seeded through splitmix64: tiny, fast, identical everywhere.
Random::Random(std::uint64_t seed) {
  for (auto& s : state_) s = splitmix64(seed);
}

std::uint64_t Random::next() {
  const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
  const std::uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotl(state_[3], 45);
  return result;
}

double Random::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
double Random::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
int Random::integer(int lo, int hi) {
  const auto span = static_cast<std::uint64_t>(hi - lo) + 1;
  return lo + static_cast<int>(next() % span);
}
bool Random::chance(double p) { return uniform() < p; }

int ModelBuilder::material(const std::string& name, Rgb base_colour) {
  for (std::size_t i = 0; i < materials_.size(); ++i)
    if (materials_[i].name == name) return static_cast<int>(i);
  materials_.push_back({name, base_colour});
  return static_cast<int>(materials_.size() - 1);
}

void ModelBuilder::begin_object(const std::string& name, int material) {
  if (material < 0 || static_cast<std::size_t>(material) >= materials_.size())
    throw std::invalid_argument("begin_object: unknown material");
  objects_.push_back({name, material, {}, {}});
}

ModelBuilder::Object& ModelBuilder::current() {
  if (objects_.empty()) throw std::logic_error("geometry added before begin_object");
  return objects_.back();
}

void ModelBuilder::triangle(P3 a, P3 b, P3 c) {
  Object& o = current();
  const auto base = static_cast<std::uint32_t>(o.positions.size() / 3);
  for (const P3& p : {a, b, c}) {
    o.positions.push_back(static_cast<float>(p.x));
    o.positions.push_back(static_cast<float>(p.y));
    o.positions.push_back(static_cast<float>(p.z));
  }
  o.indices.insert(o.indices.end(), {base, base + 1, base + 2});
}

void ModelBuilder::quad(P3 a, P3 b, P3 c, P3 d) {
  triangle(a, b, c);
  triangle(a, c, d);
}

void ModelBuilder::box(P3 lo, P3 hi) {
  const P2 fp[4] = {{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}};
  prism(fp, lo.z, hi.z);
}

void ModelBuilder::wall(P2 a, P2 b, double thickness, double z0, double z1) {
  const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
  if (len <= 0) return;
  const double nx = -dy / len * thickness / 2, ny = dx / len * thickness / 2;
  const P2 fp[4] = {{a.x - nx, a.y - ny}, {b.x - nx, b.y - ny}, {b.x + nx, b.y + ny}, {a.x + nx, a.y + ny}};
  prism(fp, z0, z1);
}

void ModelBuilder::prism(std::span<const P2> footprint, double z0, double z1) {
  if (footprint.size() < 3) return;
  std::vector<P2> ccw(footprint.begin(), footprint.end());
  if (signed_area(ccw) < 0) std::reverse(ccw.begin(), ccw.end());
  const std::size_t n = ccw.size();
  for (std::size_t i = 0; i < n; ++i) {  // side walls, facing outwards
    const P2 p = ccw[i], q = ccw[(i + 1) % n];
    quad({p.x, p.y, z0}, {q.x, q.y, z0}, {q.x, q.y, z1}, {p.x, p.y, z1});
  }
  const auto tri = triangulate_polygon(ccw);
  for (std::size_t t = 0; t + 2 < tri.size(); t += 3) {
    const P2 a = ccw[tri[t]], b = ccw[tri[t + 1]], c = ccw[tri[t + 2]];
    triangle({a.x, a.y, z1}, {b.x, b.y, z1}, {c.x, c.y, z1});  // top faces up
    triangle({a.x, a.y, z0}, {c.x, c.y, z0}, {b.x, b.y, z0});  // bottom faces down
  }
}

void ModelBuilder::floor_rect(P2 lo, P2 hi, double z) {
  quad({lo.x, lo.y, z}, {hi.x, lo.y, z}, {hi.x, hi.y, z}, {lo.x, hi.y, z});
}

std::size_t ModelBuilder::triangle_count() const {
  std::size_t n = 0;
  for (const auto& o : objects_) n += o.indices.size() / 3;
  return n;
}

std::vector<std::uint32_t> triangulate_polygon(std::span<const P2> polygon) {
  std::vector<std::uint32_t> out;
  const std::size_t n = polygon.size();
  if (n < 3) return out;
  std::vector<std::uint32_t> idx(n);
  for (std::uint32_t i = 0; i < n; ++i) idx[i] = i;
  if (signed_area(polygon) < 0) std::reverse(idx.begin(), idx.end());
  std::size_t guard = 0;
  while (idx.size() > 3 && guard++ < 4 * n * n) {
    bool clipped = false;
    for (std::size_t i = 0, m = idx.size(); i < m; ++i) {
      const std::uint32_t ia = idx[(i + m - 1) % m], ib = idx[i], ic = idx[(i + 1) % m];
      const P2 a = polygon[ia], b = polygon[ib], c = polygon[ic];
      if (cross(a, b, c) <= 0) continue;  // reflex or degenerate corner
      bool empty = true;
      for (std::uint32_t j : idx) {
        if (j == ia || j == ib || j == ic) continue;
        if (point_in_triangle(polygon[j], a, b, c)) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.insert(out.end(), {ia, ib, ic});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // degenerate input: stop rather than loop forever
  }
  if (idx.size() == 3) out.insert(out.end(), {idx[0], idx[1], idx[2]});
  return out;
}

void ModelBuilder::write_glb(const std::filesystem::path& path) const {
  using nlohmann::json;
  std::vector<std::uint8_t> bin;
  json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "throng-assetgen"}};
  doc["scene"] = 0;
  json nodes = json::array(), meshes = json::array(), accessors = json::array(), views = json::array();
  json root_nodes = json::array();

  auto add_view = [&](const void* data, std::size_t bytes, int target) {
    while (bin.size() % 4) bin.push_back(0);
    const std::size_t offset = bin.size();
    const auto* p = static_cast<const std::uint8_t*>(data);
    bin.insert(bin.end(), p, p + bytes);
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}, {"target", target}});
    return static_cast<int>(views.size() - 1);
  };

  for (const Object& o : objects_) {
    if (o.indices.empty()) continue;
    // glTF is Y up: (x, y, z)_zup -> (x, z, -y)_yup.
    std::vector<float> pos(o.positions.size());
    float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                   std::numeric_limits<float>::max()};
    float hi[3] = {-lo[0], -lo[1], -lo[2]};
    for (std::size_t i = 0; i < o.positions.size(); i += 3) {
      pos[i] = o.positions[i];
      pos[i + 1] = o.positions[i + 2];
      pos[i + 2] = -o.positions[i + 1];
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], pos[i + k]);
        hi[k] = std::max(hi[k], pos[i + k]);
      }
    }
    const int pos_view = add_view(pos.data(), pos.size() * sizeof(float), 34962);
    accessors.push_back({{"bufferView", pos_view},
                         {"componentType", 5126},
                         {"count", pos.size() / 3},
                         {"type", "VEC3"},
                         {"min", {lo[0], lo[1], lo[2]}},
                         {"max", {hi[0], hi[1], hi[2]}}});
    const int pos_acc = static_cast<int>(accessors.size() - 1);
    const int idx_view = add_view(o.indices.data(), o.indices.size() * sizeof(std::uint32_t), 34963);
    accessors.push_back(
        {{"bufferView", idx_view}, {"componentType", 5125}, {"count", o.indices.size()}, {"type", "SCALAR"}});
    const int idx_acc = static_cast<int>(accessors.size() - 1);
    meshes.push_back({{"name", o.name},
                      {"primitives",
                       {{{"attributes", {{"POSITION", pos_acc}}},
                         {"indices", idx_acc},
                         {"material", o.material},
                         {"mode", 4}}}}});
    nodes.push_back({{"name", o.name}, {"mesh", meshes.size() - 1}});
    root_nodes.push_back(nodes.size() - 1);
  }
  while (bin.size() % 4) bin.push_back(0);

  json materials = json::array();
  for (const Material& m : materials_)
    materials.push_back({{"name", m.name},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {m.colour.r, m.colour.g, m.colour.b, 1.0}},
                           {"metallicFactor", 0.0},
                           {"roughnessFactor", 1.0}}}});
  doc["scenes"] = {{{"nodes", root_nodes}}};
  doc["nodes"] = nodes;
  doc["meshes"] = meshes;
  doc["materials"] = materials;
  doc["accessors"] = accessors;
  doc["bufferViews"] = views;
  doc["buffers"] = {{{"byteLength", bin.size()}}};

  std::string text = doc.dump();
  while (text.size() % 4) text.push_back(' ');
  std::vector<std::uint8_t> out;
  out.reserve(28 + text.size() + bin.size());
  append_le(out, 0x46546C67);  // "glTF"
  append_le(out, 2);
  append_le(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  append_le(out, static_cast<std::uint32_t>(text.size()));
  append_le(out, 0x4E4F534A);  // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  append_le(out, static_cast<std::uint32_t>(bin.size()));
  append_le(out, 0x004E4942);  // "BIN\0"
  out.insert(out.end(), bin.begin(), bin.end());

  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  f.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace throng::assetgen
