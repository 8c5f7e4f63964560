#include "throng/crowd/agent_state.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace throng::crowd {
namespace {

AgentParams at(double x) {
  AgentParams p;
  p.position = {x, 0};
  return p;
}

TEST(AgentState, IdsStayStableWhenOthersAreRemoved) {
  AgentState crowd;
  std::vector<AgentId> ids;
  for (int i = 0; i < 5; ++i) ids.push_back(crowd.add(at(i)));
  crowd.remove_slot(crowd.slot_of(ids[1]));
  ASSERT_EQ(crowd.size(), 4u);
  EXPECT_EQ(crowd.slot_of(ids[1]), AgentState::kNpos);
  for (int i : {0, 2, 3, 4}) {
    const std::size_t slot = crowd.slot_of(ids[i]);
    ASSERT_NE(slot, AgentState::kNpos);
    EXPECT_EQ(crowd.id[slot], ids[i]);
    EXPECT_DOUBLE_EQ(crowd.px[slot], i);  // every array moved together
  }
  // Removing the last slot works too, and new agents get fresh ids.
  crowd.remove_slot(crowd.size() - 1);
  const AgentId fresh = crowd.add(at(9));
  EXPECT_EQ(fresh.value, 5u);
  EXPECT_DOUBLE_EQ(crowd.px[crowd.slot_of(fresh)], 9);
}

TEST(AgentState, AllArraysHaveTheSameLength) {
  AgentState crowd;
  for (int i = 0; i < 10; ++i) crowd.add(at(i));
  for (int i = 0; i < 4; ++i) crowd.remove_slot(0);
  for (std::size_t n : {crowd.px.size(), crowd.py.size(), crowd.vx.size(), crowd.vy.size(), crowd.pref_vx.size(),
                        crowd.pref_vy.size(), crowd.radius.size(), crowd.max_speed.size(),
                        crowd.max_acceleration.size(), crowd.preferred_speed.size(), crowd.group.size()})
    EXPECT_EQ(n, 6u);
}

TEST(AgentState, RejectsParametersOutOfRange) {
  AgentState crowd;
  AgentParams p;
  p.radius = 0;
  EXPECT_THROW(crowd.add(p), std::invalid_argument);
  p = {};
  p.max_speed = p.preferred_speed - 0.1;
  EXPECT_THROW(crowd.add(p), std::invalid_argument);
  p = {};
  p.position = {std::numeric_limits<double>::quiet_NaN(), 0};
  EXPECT_THROW(crowd.add(p), std::invalid_argument);
  EXPECT_TRUE(crowd.empty());
  EXPECT_THROW(crowd.remove_slot(0), std::out_of_range);
}

}  // namespace
}  // namespace throng::crowd
