// What cells.hpp declares beyond the merge itself: the cell meshes of the
// levels combined into one. The merge (merge_cells) is in merge_cells.cpp,
// with the half-edge machinery it needs.

#include "throng/navmesh/cells.hpp"

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace throng::navmesh {

namespace {

// Level heights of several meshes, by index: an index takes its height from
// the first mesh that owns it (has a cell on that level, or wrote it as its
// own level, the last entry), else from the first mesh that has it at all.
std::vector<double> merged_level_heights(const std::vector<CellMesh>& levels) {
  std::size_t size = 0;
  for (const CellMesh& m : levels) {
    size = std::max(size, m.level_heights.size());
    for (const ConvexCell& c : m.cells) size = std::max<std::size_t>(size, c.level + 1);
  }
  std::vector<double> heights(size, 0.0);
  std::vector<int> rank(size, 0);  // 0 unset, 1 from any mesh, 2 from an owner
  for (const CellMesh& m : levels) {
    std::vector<bool> owned(m.level_heights.size(), false);
    if (!owned.empty()) owned.back() = true;
    for (const ConvexCell& c : m.cells)
      if (c.level < owned.size()) owned[c.level] = true;
    for (std::size_t i = 0; i < m.level_heights.size(); ++i) {
      const int r = owned[i] ? 2 : 1;
      if (r > rank[i]) {
        rank[i] = r;
        heights[i] = m.level_heights[i];
      }
    }
  }
  return heights;
}

void append_mesh(const CellMesh& m, CellMesh& out) {
  const auto vertex_offset = static_cast<std::uint32_t>(out.vertices.size());
  const auto cell_offset = static_cast<std::uint32_t>(out.cells.size());
  const auto portal_offset = static_cast<std::int32_t>(out.portals.size());
  out.vertices.insert(out.vertices.end(), m.vertices.begin(), m.vertices.end());
  for (ConvexCell c : m.cells) {
    for (std::uint32_t& v : c.vertices) v += vertex_offset;
    for (std::int32_t& p : c.edge_portal)
      if (p != CellMesh::kNoPortal) p += portal_offset;
    out.cells.push_back(std::move(c));
  }
  for (Portal p : m.portals) {
    p.a += vertex_offset;
    p.b += vertex_offset;
    for (std::uint32_t& c : p.cells) c += cell_offset;
    out.portals.push_back(p);
  }
}

}  // namespace

CellMesh combine_levels(const std::vector<CellMesh>& levels) {
  CellMesh out;
  for (const CellMesh& m : levels) append_mesh(m, out);
  out.level_heights = merged_level_heights(levels);
  return out;
}

}  // namespace throng::navmesh
