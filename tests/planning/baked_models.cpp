#include "baked_models.hpp"

#include "throng/mesh/load_model.hpp"
#include "throng/navmesh/bake.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace throng::test {

namespace {
std::string path_of(const std::string& name) {
  const std::string generated = THRONG_GENERATED_ASSETS, external = THRONG_EXTERNAL_ASSETS, source = THRONG_SOURCE_DIR;
  if (name == "building") return source + "/assets/building.glb";
  if (name == "stadium" || name == "city") return generated + "/" + name + ".glb";
  if (name == "nav_test" || name == "dungeon" || name == "undulating") return external + "/" + name + ".obj";
  throw std::invalid_argument("no model named " + name);
}
}  // namespace

const navmesh::NavMesh& baked(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<navmesh::NavMesh>> cache;
  std::lock_guard lock(mutex);
  auto& slot = cache[name];
  if (!slot) {
    const mesh::TriangleMesh model = mesh::load_model(path_of(name));
    navmesh::BakeContext context;
    slot = std::make_unique<navmesh::NavMesh>(navmesh::bake(model, navmesh::BakeParams{}, context));
  }
  return *slot;
}

CellPoint random_cell_point(const navmesh::NavMesh& n, Rng& rng) {
  const double u1 = rng.uniform(), u2 = rng.uniform();
  // Cell by area (cumulative areas, binary search), then a fan triangle of
  // the cell by area, then a uniform point in the triangle, pulled 1e-9
  // towards its centroid so it is strictly inside.
  // Cached per mesh; a mesh built at the address of a destroyed one is told
  // apart by its cell array and count.
  static thread_local const navmesh::NavMesh* cached = nullptr;
  static thread_local const navmesh::ConvexCell* cached_cells = nullptr;
  static thread_local std::size_t cached_count = 0;
  static thread_local std::vector<double> cumulative;
  if (cached != &n || cached_cells != n.cells.cells.data() || cached_count != n.cells.cells.size()) {
    cached_cells = n.cells.cells.data();
    cached_count = n.cells.cells.size();
    cumulative.clear();
    double total = 0;
    for (const auto& c : n.cells.cells) cumulative.push_back(total += c.area);
    cached = &n;
  }
  const double target = u1 * cumulative.back();
  const auto cell = static_cast<std::uint32_t>(
      std::min<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin(),
                            cumulative.size() - 1));
  const auto& c = n.cells.cells[cell];
  const Vec2 o = n.cells.vertices[c.vertices[0]];
  std::vector<double> fan;
  double total = 0;
  for (std::size_t i = 1; i + 1 < c.vertices.size(); ++i) {
    const Vec2 a = n.cells.vertices[c.vertices[i]], b = n.cells.vertices[c.vertices[i + 1]];
    fan.push_back(total += std::abs(cross(a - o, b - o)) / 2);
  }
  const std::size_t t = std::min<std::size_t>(
      std::upper_bound(fan.begin(), fan.end(), u2 * total) - fan.begin(), fan.size() - 1);
  const Vec2 a = n.cells.vertices[c.vertices[t + 1]], b = n.cells.vertices[c.vertices[t + 2]];
  double s = rng.uniform(), r = rng.uniform();
  if (s + r > 1) s = 1 - s, r = 1 - r;
  const Vec2 p = o + s * (a - o) + r * (b - o);
  const Vec2 centroid = (o + a + b) / 3;
  return {p + 1e-9 * (centroid - p), cell};
}

}  // namespace throng::test
