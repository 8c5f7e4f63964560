#pragma once
// Where agents start and where they go: the regions of spawners and goals,
// and the layouts (grid, circle) and geometric goal rules of the open
// benchmark scenarios. Metres, in the scene's frame (Z up, after the model's
// up axis and scale are applied).

#include "throng/core/geometry.hpp"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace throng::scenario {

// box = [x0, y0, x1, y1] [Limit: x0 < x1, y0 < y1]
struct BoxRegion {
  Vec2 min = Vec2::Zero(), max = Vec2::Zero();
  friend bool operator==(const BoxRegion&, const BoxRegion&) = default;
};

// seats = "file.csv": one agent per seat, at the seat's standing position
// (the stadium's x,y,z,block,row,seat CSV).
struct SeatsRegion {
  std::filesystem::path file;   // resolved against the scene file's folder
  std::vector<Vec3> positions;  // [m] as read
};

// grid = { origin = [x, y], columns, rows, spacing }: agent (column c, row r)
// at origin + spacing·(c, r), rows outermost. `centre` may replace origin.
struct GridRegion {
  Vec2 origin = Vec2::Zero();  // [m] the agent of column 0, row 0
  std::size_t columns = 1, rows = 1;
  double spacing = 1.0;  // [m] [Limit: > 0]
  std::size_t capacity() const { return columns * rows; }
};

// circle = { centre = [x, y], radius }: agents evenly on the circle line,
// agent i at angle 2πi/count (Circle-1K).
struct CircleRegion {
  Vec2 centre = Vec2::Zero();
  double radius = 1.0;  // [m] [Limit: > 0]
};

using SpawnRegion = std::variant<BoxRegion, Polygon2, SeatsRegion, GridRegion, CircleRegion>;

// object = "exit_main": the footprint of a named object of the model.
struct ModelObject {
  std::string name;
};

using GoalRegion = std::variant<BoxRegion, Polygon2, ModelObject>;

// Area [m²] and boundary length [m] of a box or polygon region.
double area(const BoxRegion& box);
double perimeter(const BoxRegion& box);
double perimeter(const Polygon2& polygon);

// Most agents of radius `radius` whose centres fit in a region of this area
// and perimeter without overlapping: the hexagonal packing density
// π/(2√3) over the region grown by the radius (Steiner: A + P·r + π·r²).
// An upper bound; walls and furniture leave less.
std::size_t packing_capacity(double area, double perimeter, double radius);

// A simple polygon: at least 3 vertices, no repeated vertex, non-zero area and
// no two edges meeting anywhere but at their shared vertex (exact predicates).
// Returns an empty string when simple, else why not ("edges 1 and 3 cross").
std::string polygon_problem(const Polygon2& polygon);

// The spawn layouts of the open scenarios.
std::vector<Vec2> grid_positions(const GridRegion& grid);
std::vector<Vec2> circle_positions(const CircleRegion& circle, std::size_t count);

// The goal rules of the open scenarios: "antipode" p → 2c − p (Circle,
// 4-Streams, Dense); "mirror" flips one coordinate about the centre
// (Back-and-Forth: axis x, x → 2cx − x).
// "random" (city scenes): a navigable point drawn per agent in `area` (the
// spawner's box when not given), at least `min_distance` from the start;
// the runtime draws it, as it needs the navmesh.
enum class GoalRule { antipode, mirror, random };
enum class MirrorAxis { x, y };

struct RuleGoal {
  GoalRule rule = GoalRule::antipode;
  Vec2 centre = Vec2::Zero();       // [m]
  MirrorAxis axis = MirrorAxis::x;  // mirror only: the coordinate that flips
  int legs = 1;                     // [Limit: >= 1] walks alternately to the target and back to the start
  std::optional<BoxRegion> area;    // random only
  double min_distance = 0;          // [m] random only [Limit: >= 0]
  friend bool operator==(const RuleGoal&, const RuleGoal&) = default;
};

// The waypoints of an agent starting at `start`: target, start, target, ...
// (`legs` of them); the last is the final goal. Antipode and mirror only.
std::vector<Vec2> rule_waypoints(const RuleGoal& rule, const Vec2& start);

}  // namespace throng::scenario
