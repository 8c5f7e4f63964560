#include "throng/crowd/reactive.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <queue>
#include <span>
#include <vector>

namespace throng::crowd {
namespace {

// ---- Constants L&D 2004 §4.2 leaves open -------------------------------

// e, the security distance added to the sum of the radii when predicting
// agent contacts [m]: 0.1 m is a hand's breadth, enough to absorb one step of
// discretisation at walking speed (1.3 m/s · 0.1 s) once both agents react.
constexpr double kSecurityDistance = 0.1;
// e against walls [m]: smaller, since a wall does not move towards us.
constexpr double kWallSecurityDistance = 0.05;
// d_h, personal space between bodies (surface to surface) [m]: Hall's
// "close personal" distance is 0.45–0.75 m between people; 0.4 m of gap keeps
// it weak enough for the dense crowds where the paper lets it be violated.
constexpr double kPersonalSpaceAgents = 0.4;
// d_o, personal space between a body and a wall [m]: people keep about a
// shoulder's width less to walls than to each other.
constexpr double kPersonalSpaceWalls = 0.2;
// Largest repulsion of one neighbour or wall, relative to |S| [-]: at contact
// one neighbour alone turns S by at most ~27° (atan 0.5), so the personal
// space bends the path without reversing it.
constexpr double kRepulsionGain = 0.5;
// t_react of the security module [s]: 0.5 s is a pedestrian's reaction
// time; it is below both default horizons (2 s agents, 1 s walls).
constexpr double kReactionTime = 0.5;
// The reaction modules aim this far outside the contact circle [m], so that
// the tangent they propose is not predicted as a grazing contact again.
constexpr double kTangentSlack = 0.01;
// Already in contact: the left / right modules leave at this angle past the
// tangent of the contact circle [rad] (≈ 11°), so that they separate.
constexpr double kEscapeAngle = 0.2;
// Proposals the local optimisation expands at most [-]: each expansion asks
// ≤ 4 modules, so this bounds the work at ~100 predictions per agent.
constexpr int kMaxExpansions = 24;
// Braking steps S_o = S·tc/t_react of the security module [-]: against a
// static obstacle one step suffices; moving ones need a few.
constexpr int kSecurityIterations = 4;

// η weights (b_d, b_n) per module, from Fig. 11 of the paper: η(I, O, 1, 1)
// for turning and decelerating, η(I, O, 1, 5) for accelerating.
constexpr double kDirectionWeight = 1.0;
constexpr double kNormWeight = 1.0;
constexpr double kAccelerateNormWeight = 5.0;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTiny = 1e-12;

// ---- Geometry ------------------------------------------------------------

Vec2 rotated(const Vec2& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

Vec2 closest_point_on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 <= 0) return a;
  return a + ab * std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
}

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

Vec2 unit_or(const Vec2& v, const Vec2& fallback) {
  const double n = v.norm();
  return n > kTiny ? Vec2(v / n) : fallback;
}

// Inside a contact, a point moving at w away from the obstacle (n points from
// the obstacle to the point) is resolving it; any motion leaves a coincident point.
bool moving_away(const Vec2& n, const Vec2& w) { return n.norm() > 0 ? w.dot(n) > 0 : w.norm() > 0; }

// First contact t ≥ 0 of the point x0 + w·t with the capsule of radius R
// around [a, b]: the first boundary reached among the two end discs (the
// quadratic of §4.2) and the two sides (linear in t).
double capsule_contact_time(const Vec2& x0, const Vec2& w, const Vec2& a, const Vec2& b, double radius) {
  const Vec2 outward = x0 - closest_point_on_segment(x0, a, b);
  if (outward.norm() <= radius) return moving_away(outward, w) ? kInf : 0.0;
  double first = kInf;
  for (const Vec2& end : {a, b}) {
    const CollisionPrediction p = predict_collision(x0 - end, w, radius);
    if (p.contact && p.first_contact >= 0) first = std::min(first, p.first_contact);
  }
  const double length = (b - a).norm();
  if (length > 0) {
    const Vec2 along = (b - a) / length;
    const Vec2 normal = perp(along);
    const double offset = normal.dot(x0 - a), rate = normal.dot(w);
    if (std::abs(offset) > radius && offset * rate < 0) {
      const double t = (std::abs(offset) - radius) / std::abs(rate);
      const double at = along.dot(x0 + w * t - a);
      if (at >= 0 && at <= length) first = std::min(first, t);
    }
  }
  return first;
}

// ---- Obstacles: neighbours and walls, as H sees them ----------------------

// An agent is a capsule with a == b; a wall is a static capsule of radius r_H
// (the wall segment inflated by the radius of H, whose centre is a point).
struct Obstacle {
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();  // S(N); zero for walls
  double body_distance = 0.0;    // contact of the bodies: r_H + r_N, or r_H for a wall [m]
  double security_distance = 0.0;  // e [m]
  double horizon = 0.0;          // contacts later than this are not predicted [s]
  bool wall = false;
};

double distance_to(const Obstacle& o, const Vec2& p) { return (p - closest_point_on_segment(p, o.a, o.b)).norm(); }

// §4.2: "e is a minimal security distance which can eventually vary over
// time". Outside the security shell it is kept; inside it, only the bodies'
// contact is predicted, so an agent that is already close can still move.
double prediction_distance(const Obstacle& o, const Vec2& p) {
  const double guarded = o.body_distance + o.security_distance;
  return distance_to(o, p) > guarded + kTangentSlack ? guarded : o.body_distance;
}

double contact_time(const Obstacle& o, const Vec2& p, const Vec2& v) {
  return capsule_contact_time(p, v - o.velocity, o.a, o.b, prediction_distance(o, p));
}

struct Contact {
  double time = kInf;
  const Obstacle* obstacle = nullptr;
};

// The earliest predicted contact of H moving at v: within each obstacle's
// horizon, or within `common_horizon` for all when one is given.
Contact earliest_contact(const Vec2& p, const Vec2& v, std::span<const Obstacle> obstacles,
                         std::optional<double> common_horizon = {}) {
  Contact earliest;
  for (const Obstacle& o : obstacles) {
    const double t = contact_time(o, p, v);
    if (t < common_horizon.value_or(o.horizon) && t < earliest.time) earliest = {t, &o};
  }
  return earliest;
}

bool finite_self(const SelfAgent& s) {
  return finite(s.position) && finite(s.velocity) && finite(s.preferred_velocity) && std::isfinite(s.radius) &&
         std::isfinite(s.max_speed) && std::isfinite(s.max_acceleration);
}

double non_negative(double x) { return x > 0 ? x : 0.0; }  // NaN → 0

std::vector<Obstacle> collect_obstacles(const LocalProblem& problem, const AvoidanceParams& params) {
  const SelfAgent& self = problem.self;
  const double radius = non_negative(self.radius);
  std::vector<Obstacle> obstacles;
  obstacles.reserve(problem.neighbours.size() + problem.walls.size());
  for (const Disc& n : problem.neighbours) {
    if (!finite(n.position) || !finite(n.velocity) || !std::isfinite(n.radius)) continue;  // ignored, as a bad agent
    obstacles.push_back(
        {n.position, n.position, n.velocity, radius + non_negative(n.radius), kSecurityDistance, params.time_horizon,
         false});
  }
  for (const Segment2& w : problem.walls) {
    if (!finite(w.a) || !finite(w.b)) continue;
    const Obstacle wall{w.a, w.b, Vec2::Zero(), radius, kWallSecurityDistance, params.wall_time_horizon, true};
    if (distance_to(wall, self.position) > params.wall_distance + radius) continue;  // as solve_velocities
    obstacles.push_back(wall);
  }
  return obstacles;
}

// ---- Kinodynamic limits ----------------------------------------------------

// |v| ≤ max_speed and |v − current| ≤ max_change (= a_max·dt).
struct Limits {
  Vec2 current = Vec2::Zero();
  double max_speed = 0.0;
  double max_change = 0.0;

  bool allow(const Vec2& v) const {
    const double eps = 1e-12 * (1 + max_speed + current.norm());  // rounding of the corners below
    return v.norm() <= max_speed + eps && (v - current).norm() <= max_change + eps;
  }
};

Vec2 project_on_disc(const Vec2& v, const Vec2& centre, double radius) {
  const Vec2 d = v - centre;
  const double n = d.norm();
  return n <= radius ? v : Vec2(centre + d * (radius / n));
}

// The point of the intersection of the two discs closest to v: v itself, its
// projection on one disc when it lies in the other, or a corner.
Vec2 clamp_to_limits(const Vec2& v, const Limits& limits) {
  if (limits.allow(v)) return v;
  std::array<Vec2, 4> candidates{project_on_disc(v, Vec2::Zero(), limits.max_speed),
                                 project_on_disc(v, limits.current, limits.max_change), v, v};
  std::size_t count = 2;
  const double d = limits.current.norm();
  const double r1 = limits.max_speed, r2 = limits.max_change;
  if (d > kTiny) {
    const double along = (r1 * r1 - r2 * r2 + d * d) / (2 * d);
    const double across2 = r1 * r1 - along * along;
    if (across2 >= 0) {
      const Vec2 axis = limits.current / d;
      const Vec2 base = axis * along, side = perp(axis) * std::sqrt(across2);
      candidates[count++] = base + side;
      candidates[count++] = base - side;
    }
  }
  std::optional<Vec2> best;
  for (std::size_t i = 0; i < count; ++i) {
    const Vec2& c = candidates[i];
    if (finite(c) && limits.allow(c) && (!best || (c - v).norm() < (*best - v).norm())) best = c;
  }
  if (best) return *best;
  // Discs apart (already faster than max_speed + a_max·dt): brake as hard as allowed.
  return project_on_disc(Vec2::Zero(), limits.current, limits.max_change);
}

// ---- §4.2 Personal space ------------------------------------------------------

double repulsion_weight(double gap, double personal_space) {
  return kRepulsionGain * std::clamp(1.0 - gap / personal_space, 0.0, 1.0);
}

// §4.2 "Personal space": S_o = |S|·(R_S + S)/|R_S + S|, R_S the repulsions
// of the direct neighbours and of the projections of H on the walls; only
// the direction changes. If R_S + S is null, S is kept.
Vec2 keep_personal_space(const Vec2& speed, const Vec2& p, std::span<const Obstacle> obstacles) {
  const double norm = speed.norm();
  if (norm <= 0) return speed;
  Vec2 repulsion = Vec2::Zero();
  for (const Obstacle& o : obstacles) {
    const Vec2 away = p - closest_point_on_segment(p, o.a, o.b);
    const double distance = away.norm();
    if (distance <= 0) continue;  // coincident: no direction to repel along
    const double space = o.wall ? kPersonalSpaceWalls : kPersonalSpaceAgents;
    repulsion += away / distance * repulsion_weight(distance - o.body_distance, space);
  }
  const Vec2 steered = speed + norm * repulsion;
  const double steered_norm = steered.norm();
  return steered_norm > kTiny * norm ? Vec2(steered * (norm / steered_norm)) : speed;
}

// ---- §4.2 Collision reaction modules ------------------------------------------

// Unit relative velocities along which H grazes the obstacle on its left
// and on its right: D_l, D_r of §4.2, the tangents from H to the contact
// circle (for a wall, to the capsule: the outermost tangents of its ends).
struct AvoidanceDirections {
  Vec2 left;
  Vec2 right;
};

AvoidanceDirections disc_tangents(const Vec2& centre, double radius) {
  const double distance = centre.norm();
  const double half_angle = std::asin(std::min(1.0, radius / distance));
  const Vec2 toward = centre / distance;
  return {rotated(toward, half_angle), rotated(toward, -half_angle)};
}

AvoidanceDirections avoidance_directions(const Obstacle& o, const Vec2& p, const Vec2& toward_if_coincident) {
  const double radius = prediction_distance(o, p) + kTangentSlack;
  const Vec2 toward = closest_point_on_segment(p, o.a, o.b) - p;
  if (toward.norm() <= radius) {  // in contact: leave past the tangent
    const Vec2 t = unit_or(toward, toward_if_coincident);
    constexpr double angle = std::numbers::pi / 2 + kEscapeAngle;
    return {rotated(t, angle), rotated(t, -angle)};
  }
  const AvoidanceDirections at_a = disc_tangents(o.a - p, radius), at_b = disc_tangents(o.b - p, radius);
  return {cross(at_a.left, at_b.left) > 0 ? at_b.left : at_a.left,
          cross(at_a.right, at_b.right) < 0 ? at_b.right : at_a.right};
}

// Left / right avoidance: S_o = S(N) + a·D, a > 0, with |S_o| = |S|.
std::optional<Vec2> turn(const Vec2& speed, const Vec2& obstacle_velocity, const Vec2& direction) {
  const double k = obstacle_velocity.dot(direction);
  const double discriminant = k * k - obstacle_velocity.squaredNorm() + speed.squaredNorm();
  if (discriminant < 0) return std::nullopt;
  std::optional<Vec2> best;
  for (const double a : {-k + std::sqrt(discriminant), -k - std::sqrt(discriminant)}) {
    if (a <= 0) continue;
    const Vec2 s = obstacle_velocity + direction * a;
    if (!best || (s - speed).norm() < (*best - speed).norm()) best = s;
  }
  return best;
}

// Decelerate / accelerate: S_o = b·S = S(N) + a·D, a ≥ 0 (a = 0 follows
// the obstacle at its own speed), 0 ≤ b < 1 or b > 1; of D_l and D_r the one
// changing the speed least.
std::optional<Vec2> rescale(const Vec2& speed, const Vec2& obstacle_velocity, const AvoidanceDirections& directions,
                            bool accelerate) {
  std::optional<double> best;
  for (const Vec2& direction : {directions.left, directions.right}) {
    // b·S − a·D = S(N), by Cramer's rule.
    const double det = cross(speed, -direction);
    if (std::abs(det) <= kTiny * speed.norm()) continue;
    const double b = cross(obstacle_velocity, -direction) / det;
    const double a = cross(speed, obstacle_velocity) / det;
    const bool valid = a >= 0 && (accelerate ? b > 1 : b >= 0 && b < 1);
    if (valid && (!best || std::abs(b - 1) < std::abs(*best - 1))) best = b;
  }
  if (!best) return std::nullopt;
  return Vec2(speed * *best);
}

// ---- §4.2 Local optimisation ---------------------------------------------------

// (q, s, t): speed s of quality q, proposed to avoid a contact at time t.
struct Proposal {
  double quality = 1.0;
  Vec2 velocity = Vec2::Zero();
  double avoided_time = kInf;
  int order = 0;  // ties go to the earlier proposal (right before left: the driving rule)

  double key() const { return avoided_time == kInf ? kInf : quality * avoided_time; }
};

struct ByKey {
  bool operator()(const Proposal& x, const Proposal& y) const {
    return x.key() != y.key() ? x.key() < y.key() : x.order > y.order;
  }
};

using ProposalList = std::priority_queue<Proposal, std::vector<Proposal>, ByKey>;

struct Situation {
  Vec2 position;
  Vec2 wanted;  // the speed after the personal space, that η rates against
  Limits limits;
  std::span<const Obstacle> obstacles;
};

// The modules subscribed to each collision type (our reading of Fig. 11,
// whose table the text extraction garbled; close to its "minimal adjustment"
// model): turn right, turn left, decelerate and accelerate for agents ahead;
// no acceleration against a static obstacle; acceptation of a rear
// collision, since the agent behind is the one to react.
void propose_reactions(const Situation& s, const Proposal& current, const Contact& contact, CollisionType type,
                       int& order, ProposalList& list) {
  const Obstacle& o = *contact.obstacle;
  const Vec2 toward_if_coincident = unit_or(current.velocity - o.velocity, unit_or(s.wanted, Vec2::UnitX()));
  const AvoidanceDirections directions = avoidance_directions(o, s.position, toward_if_coincident);
  const auto add = [&](const std::optional<Vec2>& speed, double norm_weight) {
    if (!speed) return;
    const Vec2 v = clamp_to_limits(*speed, s.limits);
    list.push({reaction_quality(v, s.wanted, kDirectionWeight, norm_weight), v, contact.time, order++});
  };
  add(turn(current.velocity, o.velocity, directions.right), kNormWeight);
  add(turn(current.velocity, o.velocity, directions.left), kNormWeight);
  add(rescale(current.velocity, o.velocity, directions, false), kNormWeight);
  if (type != CollisionType::static_obstacle)
    add(rescale(current.velocity, o.velocity, directions, true), kAccelerateNormWeight);
}

CollisionType classify(const Vec2& p, const Vec2& v, const Contact& contact) {
  const Obstacle& o = *contact.obstacle;
  const Vec2 self_then = p + v * contact.time;
  const Vec2 other_now = closest_point_on_segment(self_then - o.velocity * contact.time, o.a, o.b);
  return classify_collision(p, v, other_now, o.velocity, contact.time);
}

// §4.2 "Local optimization algorithm": L sorted by decreasing q·t, starting
// with (1, S, ∞). The head (q, v, t) is kept if v predicts no contact before
// t; otherwise the modules of the earliest contact's type propose new speeds.
// An empty L gives the null speed. Past kMaxExpansions, the best compromise
// q·(predicted time without contact) met so far is kept.
Vec2 optimise_reactions(const Situation& s, double horizon) {
  ProposalList list;
  int order = 0;
  list.push({1.0, clamp_to_limits(s.wanted, s.limits), kInf, order++});
  Vec2 best_seen = Vec2::Zero();
  double best_score = -1;
  for (int expansion = 0; expansion < kMaxExpansions; ++expansion) {
    if (list.empty()) return clamp_to_limits(Vec2::Zero(), s.limits);
    const Proposal head = list.top();
    list.pop();
    const Contact contact = earliest_contact(s.position, head.velocity, s.obstacles);
    if (!contact.obstacle || contact.time >= head.avoided_time) return head.velocity;
    const double score = head.quality * std::min(contact.time, horizon);
    if (score > best_score) {
      best_score = score;
      best_seen = head.velocity;
    }
    const CollisionType type = classify(s.position, head.velocity, contact);
    if (type == CollisionType::rear) return head.velocity;  // acceptation module
    propose_reactions(s, head, contact, type, order, list);
  }
  return best_seen;
}

// ---- §4.2 Security module ----------------------------------------------------

double contact_within_reaction_time(const Situation& s, const Vec2& v) {
  return earliest_contact(s.position, v, s.obstacles, kReactionTime).time;
}

// §4.2 "Security module": if the next contact tc < t_react, S_o = S·tc/t_react.
// Repeated, since braking moves a moving neighbour's contact; the speed that
// keeps the latest contact wins (braking cannot help against a rear contact).
// The paper predicts tc with the current speed S(H) for inertia; here a_max·dt
// already bounds the change, so tc is predicted with the speed returned, which
// is what the guarantee is about (with S(H), dense crossings jammed: 3–12 of
// 20 agents arrived instead of 16–18).
Vec2 keep_reaction_time(const Situation& s, const Vec2& speed) {
  Vec2 best = speed;
  double best_time = contact_within_reaction_time(s, speed);
  double scale = 1.0, time = best_time;
  for (int i = 0; i < kSecurityIterations && time < kReactionTime; ++i) {
    scale *= time / kReactionTime;
    const Vec2 braked = clamp_to_limits(speed * scale, s.limits);
    time = contact_within_reaction_time(s, braked);
    if (time > best_time) {
      best = braked;
      best_time = time;
    }
  }
  return best;
}

}  // namespace

CollisionPrediction predict_collision(const Vec2& relative_position, const Vec2& relative_velocity,
                                      double contact_distance) {
  CollisionPrediction out;
  const double ss = relative_velocity.squaredNorm();
  const double ps = relative_position.dot(relative_velocity);
  const double gap = relative_position.squaredNorm() - contact_distance * contact_distance;
  if (ss <= 0) {  // no relative motion: in contact for ever, or never
    out.closest_distance = relative_position.norm();
    if (gap < 0) out = {true, -kInf, kInf, 0.0, out.closest_distance};
    return out;
  }
  out.closest_time = -ps / ss;
  out.closest_distance = (relative_position + relative_velocity * out.closest_time).norm();
  const double discriminant = ps * ps - ss * gap;
  if (discriminant <= 0) return out;  // one root or none: no collision
  // Roots of ss·t² + 2·ps·t + gap = 0 without cancellation.
  const double q = ps < 0 ? -ps + std::sqrt(discriminant) : -ps - std::sqrt(discriminant);
  const double r1 = q / ss, r2 = gap / q;
  out.first_contact = std::min(r1, r2);
  out.last_contact = std::max(r1, r2);
  out.contact = out.last_contact > 0;  // t2 ≤ 0: a past collision
  return out;
}

double predict_wall_contact(const Vec2& position, const Vec2& velocity, const Segment2& wall,
                            double contact_distance) {
  return capsule_contact_time(position, velocity, wall.a, wall.b, contact_distance);
}

CollisionType classify_collision(const Vec2& self_position, const Vec2& self_velocity, const Vec2& other_position,
                                 const Vec2& other_velocity, double contact_time) {
  if (other_velocity.norm() <= kTiny) return CollisionType::static_obstacle;
  const Vec2 self_then = self_position + self_velocity * contact_time;
  const Vec2 other_then = other_position + other_velocity * contact_time;
  if ((other_then - self_then).dot(self_velocity) < 0) return CollisionType::rear;
  return self_velocity.dot(other_velocity) < 0 ? CollisionType::front : CollisionType::back;
}

double reaction_quality(const Vec2& output, const Vec2& input, double direction_weight, double norm_weight) {
  const double out_norm = output.norm(), in_norm = input.norm();
  const double cosine = out_norm > 0 && in_norm > 0 ? std::clamp(output.dot(input) / (out_norm * in_norm), -1.0, 1.0)
                                                    : 1.0;  // a null speed has no direction to deviate
  const double direction = (1 + cosine) / 2;
  const double larger = std::max(out_norm, in_norm);
  const double norm = larger > 0 ? std::min(out_norm, in_norm) / larger : 1.0;
  return std::pow(direction, direction_weight) * std::pow(norm, norm_weight);
}

LocalResult reactive_velocity(const LocalProblem& problem, const AvoidanceParams& params) {
  const SelfAgent& self = problem.self;
  if (!finite_self(self)) return {Vec2::Zero(), false, 0, 0};
  const Limits limits{self.velocity, non_negative(self.max_speed),
                      non_negative(non_negative(self.max_acceleration) * params.dt)};
  const std::vector<Obstacle> obstacles = collect_obstacles(problem, params);
  Situation situation{self.position, keep_personal_space(self.preferred_velocity, self.position, obstacles), limits,
                      obstacles};
  const double horizon = std::max(non_negative(params.time_horizon), non_negative(params.wall_time_horizon));
  const Vec2 reacted = optimise_reactions(situation, horizon);
  const Vec2 safe = keep_reaction_time(situation, reacted);
  if (!finite(safe)) return {Vec2::Zero(), false, 0, 0};
  return {safe, contact_within_reaction_time(situation, safe) >= kReactionTime, 0, 0};
}

}  // namespace throng::crowd
