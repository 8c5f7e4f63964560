#pragma once
// Dijkstra fields towards the world's goals, one per (goal, radius class),
// built on first use and shared by every agent heading there.

#include "throng/planning/goal_field.hpp"
#include "throng/runtime/world.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <utility>

namespace throng::runtime {

// Radius classes: portals are closed by width, so agents whose radius rounds
// up to the same 5 cm share a field (a field for a slightly larger radius
// only closes portals the agent would barely fit through).
inline constexpr double kRadiusClass = 0.05;  // [m]
double radius_class(double radius);

class GoalFields {
 public:
  explicit GoalFields(const World& world) : world_(world) {}
  // Thread-safe; the field stays valid for the lifetime of this object.
  const planning::GoalField& get(std::int32_t goal, double radius);
  std::size_t size() const { return fields_.size(); }

 private:
  const World& world_;
  std::mutex mutex_;
  std::map<std::pair<std::int32_t, std::int64_t>, std::unique_ptr<planning::GoalField>> fields_;
};

}  // namespace throng::runtime
