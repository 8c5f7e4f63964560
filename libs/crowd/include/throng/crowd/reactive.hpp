#pragma once
// The reactive navigation of Lamarche & Donikian (2004, §4): a personal
// space that repels, collision prediction by the quadratic in t, reaction
// modules (turn left / right, accelerate, decelerate, accept) rated by a
// quality function η, and a security module that keeps a reaction time.
//
// Stateless: the new velocity depends only on the problem, so agents can be
// solved in any order and on any thread. The constants the paper leaves open
// (personal space, security distance, reaction time, ...) are named at the
// top of reactive.cpp with their units and reasons.

#include "throng/crowd/avoidance.hpp"

#include <limits>

namespace throng::crowd {

// New velocity for problem.self. feasible: no contact remains predicted
// within the reaction time; halvings and dropped are always 0.
LocalResult reactive_velocity(const LocalProblem& problem, const AvoidanceParams& params);

// L&D 2004 §4.2 "Collision prediction": the roots t1 ≤ t2 of
//   |P_r + S_r·t|² = R²,
// P_r the position of H relative to N, S_r its relative velocity, R the
// contact distance (sum of the radii plus the security distance). A single
// root or none is no collision; t2 ≤ 0 is a past one; t1 < 0 < t2 is a
// contact now; t1 ≥ 0 a contact at t1.
struct CollisionPrediction {
  bool contact = false;  // a contact now (t1 < 0 < t2) or ahead (t1 ≥ 0)
  double first_contact = std::numeric_limits<double>::infinity();  // t1 [s]
  double last_contact = std::numeric_limits<double>::infinity();   // t2 [s]
  double closest_time = 0.0;  // time of closest approach, may be < 0 [s]
  double closest_distance = std::numeric_limits<double>::infinity();  // |P_r + S_r·t| there [m]
};
CollisionPrediction predict_collision(const Vec2& relative_position, const Vec2& relative_velocity,
                                      double contact_distance);

// A wall is a static obstacle: the first time t ≥ 0 at which a point leaving
// `position` at `velocity` comes within `contact_distance` of the segment
// (the segment inflated into a capsule). 0 when already within it and not
// moving away, +inf when never.
double predict_wall_contact(const Vec2& position, const Vec2& velocity, const Segment2& wall,
                            double contact_distance);

// L&D 2004 §4.2, Fig. 10: the collision seen by H, from the positions C_H,
// C_N of both at the contact time.
enum class CollisionType {
  rear,             // N reaches H from behind: (C_N − C_H)·S < 0
  front,            // ahead, coming towards H: S·S(N) < 0
  back,             // ahead, going H's way (H catches it up): S·S(N) ≥ 0
  static_obstacle,  // |S(N)| = 0 (walls, standing agents)
};
CollisionType classify_collision(const Vec2& self_position, const Vec2& self_velocity, const Vec2& other_position,
                                 const Vec2& other_velocity, double contact_time);

// L&D 2004 §4.2, the quality η(S_o, S, b_d, b_n) = c_d(S_o, S)^b_d · c_n(S_o, S)^b_n in [0, 1] of
// the proposed speed `output` relative to the wanted speed `input`:
// c_d = (1 + cos∠(S_o, S)) / 2 rates the direction, c_n = min(|S_o|, |S|) /
// max(|S_o|, |S|) the norm; the weights b_d, b_n penalise the change of
// direction or of speed more.
double reaction_quality(const Vec2& output, const Vec2& input, double direction_weight, double norm_weight);

}  // namespace throng::crowd
