#pragma once
// The crowd's hot state in structure-of-arrays form: one array per quantity,
// indexed by a dense slot. Slots move when agents are removed (swap with the
// last); an agent's AgentId never changes, so outputs and tests refer to ids.

#include "throng/core/vec.hpp"

#include <cstdint>
#include <limits>
#include <vector>

namespace throng::crowd {

struct AgentId {
  std::uint32_t value = std::numeric_limits<std::uint32_t>::max();
  friend bool operator==(AgentId, AgentId) = default;
  friend auto operator<=>(AgentId, AgentId) = default;
};

// What a new agent starts with. SI units.
struct AgentParams {
  Vec2 position = Vec2::Zero();          // [m]
  Vec2 velocity = Vec2::Zero();          // [m/s]
  double radius = 0.25;                  // [m]    [Limit: > 0]
  double preferred_speed = 1.34;         // [m/s]  [Limit: >= 0]
  double max_speed = 2.0;                // [m/s]  [Limit: >= preferred_speed]
  double max_acceleration = 2.0;         // [m/s²] [Limit: > 0]
  std::uint32_t group = 0;               // profile or exit group, for output
};

class AgentState {
 public:
  std::size_t size() const { return id.size(); }
  bool empty() const { return id.empty(); }

  // Adds an agent; throws std::invalid_argument when a limit is broken.
  AgentId add(const AgentParams& params);
  // Removes the agent in `slot` by moving the last agent into it.
  void remove_slot(std::size_t slot);
  // Slot of `agent`, or kNpos when it is not (or no longer) in the crowd.
  std::size_t slot_of(AgentId agent) const;
  static constexpr std::size_t kNpos = std::numeric_limits<std::size_t>::max();

  // One array per quantity, all of length size().
  std::vector<double> px, py;            // position [m]
  std::vector<double> vx, vy;            // velocity [m/s]
  std::vector<double> pref_vx, pref_vy;  // preferred velocity [m/s]
  std::vector<double> radius, preferred_speed, max_speed, max_acceleration;
  std::vector<std::uint32_t> group;
  std::vector<AgentId> id;

 private:
  std::vector<std::size_t> slot_by_id_;  // indexed by AgentId::value
};

}  // namespace throng::crowd
