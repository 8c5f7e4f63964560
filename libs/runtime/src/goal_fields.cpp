#include "throng/runtime/goal_fields.hpp"

#include <algorithm>
#include <cmath>

namespace throng::runtime {

double radius_class(double radius) {
  return std::max(1.0, std::ceil(radius / kRadiusClass - 1e-9)) * kRadiusClass;
}

const planning::GoalField& GoalFields::get(std::int32_t goal, double radius) {
  const auto key = std::make_pair(goal, static_cast<std::int64_t>(std::llround(radius_class(radius) / kRadiusClass)));
  const std::lock_guard lock(mutex_);
  auto& field = fields_[key];
  if (!field) {
    const GoalSite& site = world_.goals.at(static_cast<std::size_t>(goal));
    field = std::make_unique<planning::GoalField>(*world_.navmesh, site.target, site.cell, radius_class(radius));
  }
  return *field;
}

}  // namespace throng::runtime
