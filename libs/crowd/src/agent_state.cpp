#include "throng/crowd/agent_state.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace throng::crowd {

namespace {
void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("agent parameter out of range: ") + what);
}
}  // namespace

AgentId AgentState::add(const AgentParams& p) {
  require(p.position.allFinite() && p.velocity.allFinite(), "position and velocity must be finite");
  require(p.radius > 0 && std::isfinite(p.radius), "radius > 0");
  require(p.preferred_speed >= 0, "preferred_speed >= 0");
  require(p.max_speed >= p.preferred_speed && std::isfinite(p.max_speed), "max_speed >= preferred_speed");
  require(p.max_acceleration > 0, "max_acceleration > 0");
  const AgentId agent{static_cast<std::uint32_t>(slot_by_id_.size())};
  slot_by_id_.push_back(size());
  px.push_back(p.position.x());
  py.push_back(p.position.y());
  vx.push_back(p.velocity.x());
  vy.push_back(p.velocity.y());
  pref_vx.push_back(0);
  pref_vy.push_back(0);
  radius.push_back(p.radius);
  preferred_speed.push_back(p.preferred_speed);
  max_speed.push_back(p.max_speed);
  max_acceleration.push_back(p.max_acceleration);
  group.push_back(p.group);
  id.push_back(agent);
  return agent;
}

void AgentState::remove_slot(std::size_t slot) {
  if (slot >= size()) throw std::out_of_range("remove_slot: no agent in slot " + std::to_string(slot));
  const std::size_t last = size() - 1;
  slot_by_id_[id[slot].value] = kNpos;
  if (slot != last) slot_by_id_[id[last].value] = slot;
  auto move_last = [&](auto& v) {
    v[slot] = v[last];
    v.pop_back();
  };
  move_last(px), move_last(py), move_last(vx), move_last(vy), move_last(pref_vx), move_last(pref_vy);
  move_last(radius), move_last(preferred_speed), move_last(max_speed), move_last(max_acceleration);
  move_last(group), move_last(id);
}

std::size_t AgentState::slot_of(AgentId agent) const {
  return agent.value < slot_by_id_.size() ? slot_by_id_[agent.value] : kNpos;
}

}  // namespace throng::crowd
