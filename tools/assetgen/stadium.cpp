// The stadium scene: a football pitch ringed by single-level stands, a
// concourse and an outer wall with exit gates. Everything stands on one floor
// because the simulator works on a horizontal slab 0.3-1.8 m above it; a seat
// row is therefore modelled as its seat back, a thin block 0.8 m high.
//
// Plan view (metres, origin at the centre spot, Z up):
//   - pitch 105 x 68, fenced by a 1.1 m wall at |x| = 56, |y| = 37.5;
//   - four straight stands whose front rows start at |y| = 40 (north, south)
//     and |x| = 59 (east, west), plus four corner stands of rows turned 45
//     degrees, filling the wedges between them;
//   - the stands' back wall, an octagon with cut corners, pierced by
//     vomitories; behind it an 11 m concourse; then the outer wall with gates.
//
// Every row strip is 0.8 m deep: a 0.45 m clearway in front (towards the
// pitch) and a 0.35 m seat back behind it. Spectators stand in the middle of
// the clearway, so the nearest obstacle is always 0.225 m away.

#include "generators.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace throng::assetgen {

namespace {

// Rows.
constexpr double kSeatWidth = 0.5;
constexpr int kSeatsPerSegment = 20;
constexpr double kSegmentLength = kSeatsPerSegment * kSeatWidth;
constexpr double kRowPitch = 0.8;
constexpr double kClearway = 0.45;
constexpr double kSeatBackDepth = kRowPitch - kClearway;
constexpr double kSeatBackHeight = 0.8;
// Corner rows are clipped by the wedge they sit in; a stub shorter than this
// is left out rather than becoming a one-seat obstacle in everybody's way.
constexpr int kMinSegmentSeats = 8;

// Aisles run from the front of a stand to its back; a slightly wider one
// separates blocks, and those are the ones that line up with vomitories.
constexpr double kAisle = 1.2;
constexpr double kBlockAisle = 1.6;

// Pitch and its fence.
constexpr double kFieldHalfX = 52.5;
constexpr double kFieldHalfY = 34.0;
constexpr double kFenceHalfX = 56.0;
constexpr double kFenceHalfY = 37.5;
constexpr double kFenceThickness = 0.3;
constexpr double kFenceHeight = 1.1;
constexpr double kFenceGap = 3.0;

// Stands: the fronts leave a walkway of about 2.3 m outside the fence.
constexpr double kStandFrontX = 59.0;
constexpr double kStandFrontY = 40.0;
constexpr int kSideRows = 32;     // north and south stands
constexpr int kEndRows = 33;      // east and west stands
constexpr int kSideColumns = 10;  // 20-seat segments per row, north and south
constexpr int kEndColumns = 7;    // east and west
constexpr double kCrossAisle = 2.0;  // between the last row and the back wall

// Walls.
constexpr double kWallThickness = 0.4;
constexpr double kWallHeight = 3.0;
constexpr double kVomitoryWidth = 2.5;
constexpr double kCornerCut = 26.0;  // legs of the back wall's cut corners
constexpr double kConcourseWidth = 11.0;
constexpr double kGroundMargin = 4.0;  // open ground outside the gates
constexpr int kSideGates = 5;          // per north / south outer wall
constexpr int kEndGates = 4;           // per east / west outer wall

// Concourse kiosks, sitting on the ring's centre line so both sides stay open.
constexpr double kKioskDepth = 2.4;
constexpr double kKioskHeight = 2.6;
constexpr double kKioskSpacing = 16.0;
constexpr double kKioskClearance = 6.0;  // from any gate or vomitory centre

constexpr double kSqrt2 = std::numbers::sqrt2;

P2 operator+(P2 a, P2 b) { return {a.x + b.x, a.y + b.y}; }
P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
P2 operator*(P2 a, double k) { return {a.x * k, a.y * k}; }
double dot(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }
double cross(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }
double length(P2 a) { return std::hypot(a.x, a.y); }

std::string padded(int value, std::size_t width) {
  std::string digits = std::to_string(value);
  return std::string(digits.size() < width ? width - digits.size() : 0, '0') + digits;
}

// A gap in a wall: the simulator sees it as a passage.
struct Opening {
  P2 centre;
  double width = 0;
};

// |x| <= half_x, |y| <= half_y and |x| + |y| <= chamfer: a rectangle with
// its four corners cut at 45 degrees. Wall centre lines use this shape.
struct Octagon {
  double half_x = 0, half_y = 0, chamfer = 0;

  // Counter-clockwise, starting with the north side (east end first).
  std::vector<P2> vertices() const {
    const double cx = chamfer - half_y, cy = chamfer - half_x;
    return {{cx, half_y}, {-cx, half_y}, {-half_x, cy}, {-half_x, -cy},
            {-cx, -half_y}, {cx, -half_y}, {half_x, -cy}, {half_x, cy}};
  }
  // The same shape moved outwards by `distance` on every side.
  Octagon grown(double distance) const {
    return {half_x + distance, half_y + distance, chamfer + distance * kSqrt2};
  }
};

// Builds a closed loop of walls through `corners`, leaving the openings out.
// Pieces are stretched past each corner just enough for neighbouring pieces
// to meet on the outside too, so no corner leaves a notch.
void closed_wall(ModelBuilder& model, const std::vector<P2>& corners, std::span<const Opening> openings,
                 double thickness, double height, int material, const std::string& prefix) {
  const std::size_t n = corners.size();
  auto direction = [&](std::size_t i) {
    const P2 d = corners[(i + 1) % n] - corners[i];
    return d * (1.0 / length(d));
  };
  auto overlap = [&](std::size_t before, std::size_t after) {
    const double turn = std::acos(std::clamp(dot(direction(before), direction(after)), -1.0, 1.0));
    return thickness / 2 * std::tan(turn / 2);
  };
  int piece = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const P2 a = corners[i], dir = direction(i);
    const double side = length(corners[(i + 1) % n] - a);
    std::vector<std::pair<double, double>> gaps;  // (start, end) along the side
    for (const Opening& o : openings) {
      const P2 rel = o.centre - a;
      const double along = dot(rel, dir);
      if (std::abs(cross(dir, rel)) < 0.5 && along > 0 && along < side)
        gaps.emplace_back(along - o.width / 2, along + o.width / 2);
    }
    std::sort(gaps.begin(), gaps.end());
    gaps.emplace_back(side + overlap(i, (i + 1) % n), 0.0);  // sentinel: end of the side
    double from = -overlap((i + n - 1) % n, i);
    for (const auto& [gap_start, gap_end] : gaps) {
      if (gap_start - from > 0.05) {
        model.begin_object(prefix + "_" + padded(++piece, 2), material);
        model.wall(a + dir * from, a + dir * gap_start, thickness, 0, height);
      }
      from = gap_end;
    }
  }
}

// Emits seat-back obstacles and the matching Seat records. Numbering, all
// from 1: blocks clockwise from the north stand, rows from the front, and
// segments and seats along the row; object names carry the same numbers, so
// seat (block 3, row 12) belongs to one of the objects "row_B03_R12_S*".
class StandBuilder {
 public:
  StandBuilder(ModelBuilder& model, std::vector<Seat>& seats)
      : model_(model), seats_(seats), material_(model.material("seat", {0.15f, 0.35f, 0.85f})) {}

  int begin_block() { return next_block_++; }

  // One row segment of `count` seats. `start` is the front edge of the row
  // strip at the segment's first seat; `along` runs along the row and `back`
  // points away from the pitch (both unit vectors).
  void segment(int block, int row, int index, P2 start, P2 along, P2 back, int count, int first_number) {
    const P2 seat_back = start + back * (kClearway + kSeatBackDepth / 2);
    model_.begin_object("row_B" + padded(block, 2) + "_R" + padded(row, 2) + "_S" + std::to_string(index),
                        material_);
    model_.wall(seat_back, seat_back + along * (count * kSeatWidth), kSeatBackDepth, 0, kSeatBackHeight);
    const P2 stand = start + back * (kClearway / 2);
    for (int j = 0; j < count; ++j) {
      const P2 p = stand + along * ((j + 0.5) * kSeatWidth);
      seats_.push_back({{p.x, p.y, 0}, block, row, first_number + j});
    }
  }

 private:
  ModelBuilder& model_;
  std::vector<Seat>& seats_;
  int material_;
  int next_block_ = 1;
};

// Splits a stand's segment columns into blocks of 2-4 columns.
std::vector<int> partition_columns(Random& random, int columns) {
  std::vector<int> blocks;
  int left = columns;
  while (left > 4) {
    const int width = random.integer(2, std::min(4, left - 2));
    blocks.push_back(width);
    left -= width;
  }
  blocks.push_back(left);
  return blocks;
}

// A straight stand facing the pitch from direction `normal`.
struct StraightStand {
  P2 normal;
  double front = 0;  // distance of the front row strip from the centre line
  int rows = 0;
  std::vector<int> blocks;  // columns per block

  P2 tangent() const { return {normal.y, -normal.x}; }
  P2 at(double depth, double along) const { return normal * depth + tangent() * along; }
  double half_length() const {
    int columns = 0;
    for (int b : blocks) columns += b;
    const auto block_count = static_cast<int>(blocks.size());
    return (columns * kSegmentLength + (columns - block_count) * kAisle + (block_count - 1) * kBlockAisle) / 2;
  }
};

// Lays the stand's rows on an aligned grid so every aisle is one straight
// line from the front walkway to the cross aisle. Returns the vomitories the
// back wall (centre line at `back_wall`) needs: one per block aisle and one
// at each end, where the aisle beside the corner stand comes out.
std::vector<Opening> build_straight_stand(StandBuilder& stands, const StraightStand& stand, double back_wall) {
  std::vector<Opening> vomitories;
  const double half = stand.half_length();
  double cursor = -half;
  for (std::size_t b = 0; b < stand.blocks.size(); ++b) {
    const int block = stands.begin_block();
    std::vector<double> starts;
    for (int c = 0; c < stand.blocks[b]; ++c) {
      starts.push_back(cursor);
      cursor += kSegmentLength + (c + 1 < stand.blocks[b] ? kAisle : 0);
    }
    for (int r = 0; r < stand.rows; ++r)
      for (std::size_t c = 0; c < starts.size(); ++c)
        stands.segment(block, r + 1, static_cast<int>(c) + 1, stand.at(stand.front + r * kRowPitch, starts[c]),
                       stand.tangent(), stand.normal, kSeatsPerSegment,
                       static_cast<int>(c) * kSeatsPerSegment + 1);
    if (b + 1 < stand.blocks.size()) {
      vomitories.push_back({stand.at(back_wall, cursor + kBlockAisle / 2), kVomitoryWidth});
      cursor += kBlockAisle;
    }
  }
  for (double end : {-half - kAisle / 2, half + kAisle / 2})
    vomitories.push_back({stand.at(back_wall, end), kVomitoryWidth});
  return vomitories;
}

// normal . p <= offset
struct HalfPlane {
  P2 normal;
  double offset = 0;
};

struct Interval {
  double lo = 0, hi = 0;
};

// The part of the line origin + t * dir inside a convex region.
Interval clip_line(std::span<const HalfPlane> region, P2 origin, P2 dir) {
  Interval out{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (const HalfPlane& h : region) {
    const double rate = dot(h.normal, dir), room = h.offset - dot(h.normal, origin);
    if (std::abs(rate) < 1e-12) {
      if (room < 0) return {0, 0};
      continue;
    }
    if (rate > 0)
      out.hi = std::min(out.hi, room / rate);
    else
      out.lo = std::max(out.lo, room / rate);
  }
  return out;
}

// A corner stand in the quadrant (sign_x, sign_y). It is worked out in the
// first quadrant and mirrored, so all four corners share one construction.
struct CornerStand {
  int sign_x = 1, sign_y = 1;
  double side_half = 0;  // half length of the adjacent north / south stand
  double end_half = 0;   // half length of the adjacent east / west stand
  Octagon back_wall;

  P2 world(P2 q) const { return {sign_x * q.x, sign_y * q.y}; }
};

// A stretch of one corner row: where it starts along the row, and its seats.
struct Piece {
  double start = 0;
  int count = 0;
};

// Splits the row span [lo, hi] into segments laid outwards from an aisle on
// `axis`, one segment pitch apart, so every aisle lies on the same line in
// every row; only the outermost segment on each side is shortened.
std::vector<Piece> lay_corner_row(double lo, double hi, double axis) {
  const double pitch = kSegmentLength + kAisle;
  auto seats_in = [](double room) {
    return std::min(kSeatsPerSegment, static_cast<int>(std::floor(room / kSeatWidth + 1e-9)));
  };
  std::vector<Piece> pieces;
  for (double start = axis + kAisle / 2;; start += pitch) {
    const int count = seats_in(hi - start);
    if (count < kMinSegmentSeats) break;
    pieces.push_back({start, count});
  }
  for (double end = axis - kAisle / 2;; end -= pitch) {
    const int count = seats_in(end - lo);
    if (count < kMinSegmentSeats) break;
    pieces.push_back({end - count * kSeatWidth, count});
  }
  std::sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) { return a.start < b.start; });
  return pieces;
}

// Rows parallel to the cut corner, filling the wedge between the two
// neighbouring stands. Worked out in the first quadrant: rows advance along
// `back` = (1, 1) / sqrt 2, and a row position u along (1, -1) / sqrt 2.
// Returns the vomitories the cut corner of the back wall needs.
std::vector<Opening> build_corner_stand(StandBuilder& stands, const CornerStand& corner) {
  const P2 back = {1 / kSqrt2, 1 / kSqrt2}, along = {1 / kSqrt2, -1 / kSqrt2};
  const double behind_rows = kWallThickness / 2 + kCrossAisle;
  const Octagon& wall = corner.back_wall;
  // Aisles of kAisle separate the corner from both neighbouring stands.
  const HalfPlane region[] = {
      {{-1, 0}, -(corner.side_half + kAisle)},
      {{0, -1}, -(corner.end_half + kAisle)},
      {{1, 0}, wall.half_x - behind_rows},
      {{0, 1}, wall.half_y - behind_rows},
      {back, wall.chamfer / kSqrt2 - behind_rows},
  };
  // The wedge's axis: equally far from both neighbouring stands.
  const double axis = (corner.side_half - corner.end_half) / kSqrt2;
  const double first = (kStandFrontX + kStandFrontY) / kSqrt2;  // through the stands' front corner
  const double last = wall.chamfer / kSqrt2 - behind_rows - kRowPitch;

  const int block = stands.begin_block();
  int row = 0;
  for (double depth = first; depth <= last + 1e-9; depth += kRowPitch) {
    // The whole row strip, clearway included, must lie inside the region.
    const Interval front = clip_line(region, back * depth, along);
    const Interval rear = clip_line(region, back * (depth + kRowPitch), along);
    const auto pieces = lay_corner_row(std::max(front.lo, rear.lo), std::min(front.hi, rear.hi), axis);
    if (pieces.empty()) continue;  // the wedge's tip: left open as walkway
    ++row;
    int number = 1;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      const P2 start = corner.world(back * depth + along * pieces[i].start);
      stands.segment(block, row, static_cast<int>(i) + 1, start, corner.world(along), corner.world(back),
                     pieces[i].count, number);
      number += pieces[i].count;
    }
  }

  // Vomitories through the cut corner where the axis and its neighbouring
  // aisles meet it, unless too close to the cut's ends.
  const double wall_lo = (wall.chamfer - 2 * wall.half_y) / kSqrt2;
  const double wall_hi = (2 * wall.half_x - wall.chamfer) / kSqrt2;
  std::vector<Opening> vomitories;
  for (int k = -1; k <= 1; ++k) {
    const double u = axis + k * (kSegmentLength + kAisle);
    if (u - kVomitoryWidth / 2 > wall_lo + 1 && u + kVomitoryWidth / 2 < wall_hi - 1)
      vomitories.push_back({corner.world(back * (wall.chamfer / kSqrt2) + along * u), kVomitoryWidth});
  }
  return vomitories;
}

// Fence around the pitch, with a few gaps for stewards and emergency access.
void build_fence(ModelBuilder& model, Random& random, int material) {
  std::vector<Opening> gaps;
  for (double sy : {1.0, -1.0})
    for (double x : {-28.0, 28.0}) gaps.push_back({{x + random.uniform(-4, 4), sy * kFenceHalfY}, kFenceGap});
  for (double sx : {1.0, -1.0}) gaps.push_back({{sx * kFenceHalfX, random.uniform(-6, 6)}, kFenceGap});
  const std::vector<P2> corners = {
      {kFenceHalfX, kFenceHalfY}, {-kFenceHalfX, kFenceHalfY}, {-kFenceHalfX, -kFenceHalfY}, {kFenceHalfX, -kFenceHalfY}};
  closed_wall(model, corners, gaps, kFenceThickness, kFenceHeight, material, "wall_fence");
}

struct Gate {
  Opening opening;
  bool runs_along_x = true;  // the wall through it
};

// Gates spread evenly along the outer wall's straight sides, jittered; kept
// off the cut corners so every marker is an axis-aligned floor rectangle.
std::vector<Gate> place_gates(Random& random, const Octagon& outer) {
  std::vector<Gate> gates;
  auto spread = [&](int count, double half, auto&& place) {
    const double usable = half - 4, spacing = 2 * usable / count;
    for (int i = 0; i < count; ++i) {
      const double at = -usable + (i + 0.5) * spacing + random.uniform(-0.15, 0.15) * spacing;
      place(at, random.uniform(3.2, 4.8));
    }
  };
  const double side_half = outer.chamfer - outer.half_y, end_half = outer.chamfer - outer.half_x;
  for (double sy : {1.0, -1.0})
    spread(kSideGates, side_half, [&](double x, double w) { gates.push_back({{{x, sy * outer.half_y}, w}, true}); });
  for (double sx : {1.0, -1.0})
    spread(kEndGates, end_half, [&](double y, double w) { gates.push_back({{{sx * outer.half_x, y}, w}, false}); });
  return gates;
}

void mark_gates(ModelBuilder& model, const std::vector<Gate>& gates) {
  const int material = model.material("exit", {0.1f, 0.9f, 0.3f});
  int number = 0;
  for (const Gate& g : gates) {
    const P2 c = g.opening.centre;
    const double half_w = g.opening.width / 2, half_t = kWallThickness / 2;
    const P2 half = g.runs_along_x ? P2{half_w, half_t} : P2{half_t, half_w};
    model.begin_object("exit_gate_" + padded(++number, 2), material);
    model.floor_rect(c - half, c + half, 0.01);
  }
}

// Kiosks along the concourse's centre line, kept clear of every opening so
// none of them sits in a stream of people leaving a vomitory or a gate.
void build_kiosks(ModelBuilder& model, Random& random, const Octagon& centre_line,
                  std::span<const Opening> openings) {
  const int material = model.material("kiosk", {0.85f, 0.55f, 0.2f});
  const std::vector<P2> corners = centre_line.vertices();
  int number = 0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const P2 a = corners[i], b = corners[(i + 1) % corners.size()];
    const double side = length(b - a);
    const int slots = static_cast<int>((side - 8) / kKioskSpacing);
    if (slots <= 0) continue;
    const P2 dir = (b - a) * (1 / side);
    const double spacing = (side - 8) / slots;
    for (int s = 0; s < slots; ++s) {
      const P2 centre = a + dir * (4 + (s + 0.5) * spacing);
      const bool clear = std::none_of(openings.begin(), openings.end(), [&](const Opening& o) {
        return length(o.centre - centre) < kKioskClearance;
      });
      if (!random.chance(0.75) || !clear) continue;
      const double half = random.uniform(1.5, 2.25);
      model.begin_object("kiosk_" + padded(++number, 2), material);
      model.wall(centre - dir * half, centre + dir * half, kKioskDepth, 0, kKioskHeight);
    }
  }
}

}  // namespace

void generate_stadium(ModelBuilder& model, Random& random, std::vector<Seat>& seats) {
  const int wall_material = model.material("wall", {0.72f, 0.7f, 0.66f});

  // Stand extents first: the corner stands and walls are fitted around them.
  StraightStand north{{0, 1}, kStandFrontY, kSideRows, partition_columns(random, kSideColumns)};
  StraightStand east{{1, 0}, kStandFrontX, kEndRows, partition_columns(random, kEndColumns)};
  StraightStand south{{0, -1}, kStandFrontY, kSideRows, partition_columns(random, kSideColumns)};
  StraightStand west{{-1, 0}, kStandFrontX, kEndRows, partition_columns(random, kEndColumns)};
  const double behind_rows = kCrossAisle + kWallThickness / 2;
  Octagon back_wall;
  back_wall.half_x = kStandFrontX + kEndRows * kRowPitch + behind_rows;
  back_wall.half_y = kStandFrontY + kSideRows * kRowPitch + behind_rows;
  back_wall.chamfer = back_wall.half_x + back_wall.half_y - kCornerCut;
  const Octagon outer_wall = back_wall.grown(kConcourseWidth + kWallThickness);

  model.begin_object("ground", model.material("ground", {0.5f, 0.5f, 0.5f}));
  const double ground_x = outer_wall.half_x + kGroundMargin, ground_y = outer_wall.half_y + kGroundMargin;
  model.box({-ground_x, -ground_y, -0.2}, {ground_x, ground_y, 0});
  model.begin_object("field", model.material("field", {0.2f, 0.6f, 0.2f}));
  model.floor_rect({-kFieldHalfX, -kFieldHalfY}, {kFieldHalfX, kFieldHalfY}, 0.01);
  build_fence(model, random, wall_material);

  // Clockwise from the north stand, so block numbers run round the ground.
  StandBuilder stands(model, seats);
  std::vector<Opening> vomitories;
  auto add = [&](const std::vector<Opening>& more) { vomitories.insert(vomitories.end(), more.begin(), more.end()); };
  add(build_straight_stand(stands, north, back_wall.half_y));
  add(build_corner_stand(stands, {1, 1, north.half_length(), east.half_length(), back_wall}));
  add(build_straight_stand(stands, east, back_wall.half_x));
  add(build_corner_stand(stands, {1, -1, south.half_length(), east.half_length(), back_wall}));
  add(build_straight_stand(stands, south, back_wall.half_y));
  add(build_corner_stand(stands, {-1, -1, south.half_length(), west.half_length(), back_wall}));
  add(build_straight_stand(stands, west, back_wall.half_x));
  add(build_corner_stand(stands, {-1, 1, north.half_length(), west.half_length(), back_wall}));
  closed_wall(model, back_wall.vertices(), vomitories, kWallThickness, kWallHeight, wall_material, "wall_back");

  const std::vector<Gate> gates = place_gates(random, outer_wall);
  std::vector<Opening> openings;
  for (const Gate& g : gates) openings.push_back(g.opening);
  closed_wall(model, outer_wall.vertices(), openings, kWallThickness, kWallHeight, wall_material, "wall_outer");
  mark_gates(model, gates);

  openings.insert(openings.end(), vomitories.begin(), vomitories.end());
  build_kiosks(model, random, back_wall.grown(kConcourseWidth / 2 + kWallThickness / 2), openings);
}

}  // namespace throng::assetgen
