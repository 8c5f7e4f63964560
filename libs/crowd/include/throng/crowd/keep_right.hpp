#pragma once
// Walkers facing oncoming people keep to their right, as pedestrians in most
// countries do: each agent's preferred velocity turns clockwise by an angle
// that grows with the oncoming agents ahead of it, nearer ones counting
// more. Both streams of a counterflow then drift to their own side before
// they meet, and lanes form instead of a jam that no local model can undo.
//
//   w_i = Σ_c (1 − d_c / R) · n_c over the cells c of side R/4 ahead of i's
//         cell (centre to centre, d_c ≤ R), n_c the agents in c whose
//         heading's 45° sector is 135°-225° from i's (oncoming)
//   θ_i = θ_max · min(1, w_i / w_full)

#include "throng/crowd/agent_state.hpp"

namespace throng::crowd {

struct KeepRightParams {
  double radius = 5.0;     // [m] R: how far ahead oncoming people are seen [Limit: > 0]
  double max_angle_deg = 35.0;  // θ_max [Limit: 0..90]
  double full_weight = 2.0;     // w_full: this much oncoming weight turns by θ_max [Limit: > 0]
};

// Turns every agent's preferred velocity (pref_vx, pref_vy) in place; its
// length is kept. Deterministic, whatever the thread count.
void apply_keep_right(AgentState& agents, const KeepRightParams& params = {});

}  // namespace throng::crowd
