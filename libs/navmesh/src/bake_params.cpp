#include "throng/navmesh/bake_params.hpp"

#include "throng/core/error.hpp"

#include <cmath>
#include <string>

namespace throng::navmesh {

namespace {
void require(bool ok, const char* key, const std::string& limit, double value) {
  if (!ok || !std::isfinite(value))
    throw InputError("bake." + std::string(key) + " must be " + limit + ", got " + std::to_string(value));
}
}  // namespace

void check(const BakeParams& p) {
  require(p.step_height >= 0, "step_height", ">= 0 m", p.step_height);
  require(p.head_height > p.step_height, "head_height", "> step_height", p.head_height);
  require(p.max_slope_deg >= 0 && p.max_slope_deg <= 89, "max_slope_deg", "within 0..89 degrees", p.max_slope_deg);
  require(p.cell_size > 0, "cell_size", "> 0 m", p.cell_size);
  require(p.min_region_area >= 0, "min_region_area", ">= 0 m2", p.min_region_area);
  require(p.min_region_fraction >= 0 && p.min_region_fraction <= 1, "min_region_fraction", "within 0..1",
          p.min_region_fraction);
  require(p.collinear_angle_deg >= 0 && p.collinear_angle_deg < 90, "collinear_angle_deg", "within 0..90 degrees",
          p.collinear_angle_deg);
  require(p.collinear_distance >= 0, "collinear_distance", ">= 0 m", p.collinear_distance);
  require(p.key_points >= 1 && p.key_points <= 64, "key_points", "within 1..64", p.key_points);
  require(p.agent_radius >= 0, "agent_radius", ">= 0 m", p.agent_radius);
  require(p.max_node_boundary_keys >= 2, "max_node_boundary_keys", ">= 2", p.max_node_boundary_keys);
  for (const Vec3& s : p.seeds)
    require(s.allFinite(), "seeds", "finite coordinates", s.allFinite() ? 0.0 : NAN);
}

}  // namespace throng::navmesh
