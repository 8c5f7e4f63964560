// The default evacuation scene: one office floor of 60 x 40 m.
//
// The plan is a stack of horizontal bands (south to north):
//
//   offices | corridor S | meeting row | lobby + open plan | meeting row |
//   corridor N | offices
//
// Every room in a band of rooms opens onto the adjacent corridor, so each room
// is reachable by construction. The lobby sits at the west end of the middle
// band and reaches out across both meeting rows to meet both corridors; the
// open-plan area is entered from the lobby and through passages cut across the
// meeting rows. The main exit is in the lobby's west wall, the side exit at
// the east end of corridor S.
//
// Furniture is placed by proposing candidate boxes and keeping only those that
// pass one rule set (see fits()): inside the room, no narrow slits against
// walls or other furniture, and nothing in front of any opening.

#include "generators.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace throng::assetgen {

namespace {

constexpr double kWidth = 60.0;  // centre lines of the outer walls: x in [0, kWidth]
constexpr double kDepth = 40.0;  // and y in [0, kDepth]
constexpr double kWallHeight = 3.0;
constexpr double kHalfWall = 0.1;      // walls are 0.2 m thick
constexpr double kClearance = 0.9;     // narrowest gap a person must fit through
constexpr double kDoorApproach = 1.2;  // kept free in front of every opening
constexpr double kEps = 1e-6;

constexpr double kDeskLength = 1.6, kDeskDepth = 0.8, kDeskHeight = 0.75;
constexpr double kCabinetLength = 0.9, kCabinetDepth = 0.45, kCabinetHeight = 1.8;
constexpr double kCounterHeight = 1.1, kLowTableHeight = 0.45;

struct Span {
  double lo = 0, hi = 0;
};

struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

double width(const Rect& r) { return r.x1 - r.x0; }
double height(const Rect& r) { return r.y1 - r.y0; }

bool interiors_overlap(const Rect& a, const Rect& b) {
  return a.x0 < b.x1 - kEps && b.x0 < a.x1 - kEps && a.y0 < b.y1 - kEps && b.y0 < a.y1 - kEps;
}

double distance(const Rect& a, const Rect& b) {
  const double dx = std::max({0.0, a.x0 - b.x1, b.x0 - a.x1});
  const double dy = std::max({0.0, a.y0 - b.y1, b.y0 - a.y1});
  return std::hypot(dx, dy);
}

// A straight wall whose openings (doors, passages, exits) are left out when
// it is emitted. Keeping openings as data lets furniture avoid them later.
struct WallLine {
  bool along_x = true;  // runs along x at y = at, otherwise along y at x = at
  double at = 0;
  Span extent;
  bool outer = false;
  std::vector<Span> openings;
};

enum class FurnitureKind { desk, table, counter, cabinet };

struct Furniture {
  Rect footprint;
  double height = 0;
  FurnitureKind kind = FurnitureKind::desk;
};

struct Plan {
  std::vector<WallLine> walls;
  std::vector<Rect> keep_clear;  // approach zones on both sides of every opening
  std::vector<Furniture> furniture;
  Span main_exit, side_exit;     // along the west and east outer walls
};

enum class Use { office, meeting, storage, opening };

struct Segment {
  Span x;
  Use use = Use::office;
};

// A band of rooms between two horizontal wall lines; rooms open onto the
// corridor on the `door_on_north` side.
struct Row {
  Span y;
  std::size_t south_line = 0, north_line = 0;
  bool door_on_north = true;
  std::vector<Segment> segments;
};

// The y coordinates of the wall lines between the bands, south to north.
struct Bands {
  double office_s = 0, corridor_s = 0, meeting_s = 0;  // tops of the southern bands
  double meeting_n = 0, corridor_n = 0, office_n = 0;  // bottoms of the northern bands
};

std::size_t add_wall(Plan& plan, bool along_x, double at, Span extent, bool outer = false) {
  plan.walls.push_back({along_x, at, extent, outer, {}});
  return plan.walls.size() - 1;
}

void add_opening(Plan& plan, std::size_t line, Span span) {
  WallLine& wall = plan.walls[line];
  wall.openings.push_back(span);
  // The zone is a little wider than the opening so nothing stands right at
  // the jambs either.
  const double reach = kHalfWall + kDoorApproach, side = 0.2;
  plan.keep_clear.push_back(wall.along_x
                                ? Rect{span.lo - side, wall.at - reach, span.hi + side, wall.at + reach}
                                : Rect{wall.at - reach, span.lo - side, wall.at + reach, span.hi + side});
}

// Fisher-Yates with our own generator: std::shuffle's use of randomness is
// implementation-defined, which would break seed reproducibility.
template <class T>
void shuffle(std::vector<T>& items, Random& random) {
  for (std::size_t i = items.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(random.integer(0, static_cast<int>(i) - 1));
    std::swap(items[i - 1], items[j]);
  }
}

// Splits `length` into consecutive widths drawn by `draw`, scaled so they add
// up exactly; the scale stays close to 1 by choosing whether the last draw is
// kept or dropped.
template <class Draw>
std::vector<double> split_span(double length, Draw draw) {
  std::vector<double> widths;
  double sum = 0;
  while (sum < length) {
    widths.push_back(draw());
    sum += widths.back();
  }
  const double without_last = sum - widths.back();
  if (widths.size() > 1 && length / without_last - 1 < 1 - length / sum) {
    widths.pop_back();
    sum = without_last;
  }
  for (double& w : widths) w *= length / sum;
  return widths;
}

// Rooms wide enough for a table and chairs become meeting rooms.
Use use_for_width(double w) { return w > 5.5 ? Use::meeting : Use::office; }

// Appends consecutive rooms covering `x`, their widths drawn by `draw`.
template <class Draw>
void append_rooms(std::vector<Segment>& segments, Span x, Draw draw) {
  double at = x.lo;
  for (double w : split_span(x.hi - x.lo, draw)) {
    segments.push_back({{at, at + w}, use_for_width(w)});
    at += w;
  }
  segments.back().x.hi = x.hi;  // absorb rounding so rows close exactly
}

// Office rows: mostly small offices, now and then a meeting room.
std::vector<Segment> office_row_segments(Random& random) {
  std::vector<Segment> segments;
  append_rooms(segments, {0, kWidth},
               [&] { return random.chance(0.15) ? random.uniform(6.0, 8.0) : random.uniform(3.0, 4.5); });
  return segments;
}

// Meeting rows: a corner room, the lobby's arm to the corridor, then meeting
// rooms and offices interrupted by two passages into the open-plan area.
std::vector<Segment> meeting_row_segments(Random& random, double corner_width, double lobby_width) {
  std::vector<Segment> segments = {{{0, corner_width}, random.chance(0.5) ? Use::storage : Use::office},
                                   {{corner_width, lobby_width}, Use::opening}};
  const double length = kWidth - lobby_width;
  const double passages[2] = {lobby_width + random.uniform(0.22, 0.35) * length,
                              lobby_width + random.uniform(0.60, 0.75) * length};
  auto draw = [&] { return random.chance(0.5) ? random.uniform(6.0, 8.5) : random.uniform(3.2, 4.5); };
  double x = lobby_width;
  for (double start : passages) {
    const double passage_width = random.uniform(2.0, 2.4);
    append_rooms(segments, {x, start}, draw);
    segments.push_back({{start, start + passage_width}, Use::opening});
    x = start + passage_width;
  }
  append_rooms(segments, {x, kWidth}, draw);
  return segments;
}

// Big rooms get a second door: one door would be a bottleneck when full.
void add_room_doors(Plan& plan, const Row& row, Span x, Random& random) {
  const std::size_t line = row.door_on_north ? row.north_line : row.south_line;
  const double margin = 0.3;
  const double lo = x.lo + kHalfWall + margin, hi = x.hi - kHalfWall - margin;
  if (x.hi - x.lo > 6.0) {
    const double w1 = random.uniform(0.95, 1.15), w2 = random.uniform(0.95, 1.15);
    const double slack = 0.4 * (hi - lo);
    const double a = lo + random.uniform(0.0, slack - w1);
    const double b = hi - random.uniform(0.0, slack - w2);
    add_opening(plan, line, {a, a + w1});
    add_opening(plan, line, {b - w2, b});
  } else {
    const double w = random.uniform(0.95, 1.15);
    const double a = lo + random.uniform(0.0, hi - lo - w);
    add_opening(plan, line, {a, a + w});
  }
}

void build_row_walls(Plan& plan, const Row& row, Random& random) {
  for (std::size_t i = 0; i < row.segments.size(); ++i) {
    const Segment& s = row.segments[i];
    if (i > 0) add_wall(plan, false, s.x.lo, row.y);
    if (s.use == Use::opening) {
      // Neighbouring side walls close the ends, so the gap spans wall to wall.
      const Span gap{s.x.lo + kHalfWall, s.x.hi - kHalfWall};
      add_opening(plan, row.south_line, gap);
      add_opening(plan, row.north_line, gap);
    } else {
      add_room_doors(plan, row, s.x, random);
    }
  }
}

Rect interior(Span x, Span y) { return {x.lo + kHalfWall, y.lo + kHalfWall, x.hi - kHalfWall, y.hi - kHalfWall}; }

// The placement rule for every piece of furniture. Gaps are either zero
// (standing against a wall or forming a cluster) or wide enough to walk
// through; anything in between would be a slit that traps agents.
bool fits(const Plan& plan, const Rect& room, const Rect& item) {
  if (item.x0 < room.x0 - kEps || item.y0 < room.y0 - kEps || item.x1 > room.x1 + kEps || item.y1 > room.y1 + kEps)
    return false;
  for (double gap : {item.x0 - room.x0, room.x1 - item.x1, item.y0 - room.y0, room.y1 - item.y1})
    if (gap > kEps && gap < kClearance) return false;
  for (const Rect& zone : plan.keep_clear)
    if (interiors_overlap(zone, item)) return false;
  for (const Furniture& other : plan.furniture) {
    if (interiors_overlap(other.footprint, item)) return false;
    const double d = distance(other.footprint, item);
    if (d > kEps && d < kClearance) return false;
  }
  return true;
}

bool try_place(Plan& plan, const Rect& room, const Rect& item, FurnitureKind kind, double h) {
  if (!fits(plan, room, item)) return false;
  plan.furniture.push_back({item, h, kind});
  return true;
}

// Rooms in rows are furnished in a frame where u runs along the corridor and
// v is the distance from the back wall (the one without doors), so one
// routine serves rooms on both sides of a corridor.
struct RoomFrame {
  Rect inner;
  bool door_on_north = true;

  double u_size() const { return width(inner); }
  double v_size() const { return height(inner); }
  Rect local(double u0, double v0, double u1, double v1) const {
    if (door_on_north) return {inner.x0 + u0, inner.y0 + v0, inner.x0 + u1, inner.y0 + v1};
    return {inner.x0 + u0, inner.y1 - v1, inner.x0 + u1, inner.y1 - v0};
  }
};

// Places up to `wanted` of the candidates, in random order.
int place_some(Plan& plan, const Rect& room, std::vector<Rect> candidates, int wanted, FurnitureKind kind, double h,
               Random& random) {
  shuffle(candidates, random);
  int placed = 0;
  for (const Rect& c : candidates)
    if (placed < wanted && try_place(plan, room, c, kind, h)) ++placed;
  return placed;
}

std::vector<Rect> side_cabinet_spots(const RoomFrame& f) {
  const double u = f.u_size(), mid = f.v_size() / 2;
  return {f.local(0, mid - kCabinetLength / 2, kCabinetDepth, mid + kCabinetLength / 2),
          f.local(u - kCabinetDepth, mid - kCabinetLength / 2, u, mid + kCabinetLength / 2),
          f.local(0, 0, kCabinetLength, kCabinetDepth), f.local(u - kCabinetLength, 0, u, kCabinetDepth)};
}

void furnish_office(Plan& plan, const RoomFrame& f, Random& random) {
  const double u = f.u_size();
  std::vector<Rect> desks = {
      f.local(0, 0, kDeskLength, kDeskDepth),                                    // back corners, facing the wall
      f.local(u - kDeskLength, 0, u, kDeskDepth),
      f.local((u - kDeskLength) / 2, 0, (u + kDeskLength) / 2, kDeskDepth),     // centred on the back wall
      f.local(0, 0, kDeskDepth, kDeskLength),                                    // against a side wall
      f.local(u - kDeskDepth, 0, u, kDeskLength)};
  const int wanted = u >= 2 * kDeskLength + kClearance ? 2 : 1;
  place_some(plan, f.inner, desks, wanted, FurnitureKind::desk, kDeskHeight, random);
  if (random.chance(0.7))
    place_some(plan, f.inner, side_cabinet_spots(f), 1, FurnitureKind::cabinet, kCabinetHeight, random);
}

void furnish_meeting_room(Plan& plan, const RoomFrame& f, Random& random) {
  const double u = f.u_size(), v = f.v_size();
  // Room for chairs around the table: about 1.3 m on every side.
  const double length = std::clamp(u - 2.8, 1.8, 4.2) * random.uniform(0.85, 1.0);
  const double depth = std::clamp(v - 3.4, 0.9, 1.4);
  const double cu = u / 2 + random.uniform(-0.3, 0.3), cv = v / 2 - random.uniform(0.0, 0.4);
  const Rect jittered = f.local(cu - length / 2, cv - depth / 2, cu + length / 2, cv + depth / 2);
  const Rect centred = f.local((u - length) / 2, (v - depth) / 2, (u + length) / 2, (v + depth) / 2);
  if (!try_place(plan, f.inner, jittered, FurnitureKind::table, kDeskHeight))
    try_place(plan, f.inner, centred, FurnitureKind::table, kDeskHeight);
  const std::vector<Rect> corners = {f.local(0, 0, kCabinetLength, kCabinetDepth),
                                     f.local(u - kCabinetLength, 0, u, kCabinetDepth)};
  place_some(plan, f.inner, corners, random.integer(0, 2), FurnitureKind::cabinet, kCabinetHeight, random);
}

// A row of cabinets along the back wall from one corner, plus maybe one on a
// side wall; touching cabinets form a single block, so no slits appear.
void furnish_storage(Plan& plan, const RoomFrame& f, Random& random) {
  const double u = f.u_size();
  const int count = random.integer(2, 4);
  const bool from_left = random.chance(0.5);
  for (int i = 0; i < count; ++i) {
    const double a = i * kCabinetLength;
    const Rect r = from_left ? f.local(a, 0, a + kCabinetLength, kCabinetDepth)
                             : f.local(u - a - kCabinetLength, 0, u - a, kCabinetDepth);
    if (!try_place(plan, f.inner, r, FurnitureKind::cabinet, kCabinetHeight)) break;
  }
  place_some(plan, f.inner, side_cabinet_spots(f), 1, FurnitureKind::cabinet, kCabinetHeight, random);
}

void furnish_row(Plan& plan, const Row& row, Random& random) {
  for (const Segment& s : row.segments) {
    const RoomFrame frame{interior(s.x, row.y), row.door_on_north};
    switch (s.use) {
      case Use::office: furnish_office(plan, frame, random); break;
      case Use::meeting: furnish_meeting_room(plan, frame, random); break;
      case Use::storage: furnish_storage(plan, frame, random); break;
      case Use::opening: break;
    }
  }
}

// Clusters of four desks (two facing two) on a jittered grid, with aisles
// wider than the clearance; an occasional cluster gives way to a table.
void furnish_open_plan(Plan& plan, const Rect& room, Random& random) {
  const double cluster_u = 2 * kDeskLength, cluster_v = 2 * kDeskDepth;
  const double aisle_u = random.uniform(1.6, 2.2), aisle_v = random.uniform(1.4, 1.9);
  const double margin = 1.0;
  const int columns = static_cast<int>((width(room) - 2 * margin + aisle_u) / (cluster_u + aisle_u));
  const int rows = static_cast<int>((height(room) - 2 * margin + aisle_v) / (cluster_v + aisle_v));
  const double used_u = columns * (cluster_u + aisle_u) - aisle_u, used_v = rows * (cluster_v + aisle_v) - aisle_v;
  const double u0 = room.x0 + (width(room) - used_u) / 2, v0 = room.y0 + (height(room) - used_v) / 2;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      const double x = u0 + c * (cluster_u + aisle_u) + random.uniform(-0.2, 0.2);
      const double y = v0 + r * (cluster_v + aisle_v);
      if (random.chance(0.12)) {
        const Rect table{x + 0.6, y + 0.3, x + cluster_u - 0.6, y + cluster_v - 0.3};
        try_place(plan, room, table, FurnitureKind::table, kDeskHeight);
        continue;
      }
      // The whole cluster must fit, else a partial one could leave slits.
      if (!fits(plan, room, {x, y, x + cluster_u, y + cluster_v})) continue;
      for (int i = 0; i < 4; ++i) {
        const double dx = (i % 2) * kDeskLength, dy = (i / 2) * kDeskDepth;
        try_place(plan, room, {x + dx, y + dy, x + dx + kDeskLength, y + dy + kDeskDepth}, FurnitureKind::desk,
                  kDeskHeight);
      }
    }
  }
  // Cabinets against the long walls where doors and passages allow.
  std::vector<Rect> spots;
  for (double x = room.x0 + 1.0; x + kCabinetLength < room.x1 - 1.0; x += 4.0) {
    spots.push_back({x, room.y0, x + kCabinetLength, room.y0 + kCabinetDepth});
    spots.push_back({x, room.y1 - kCabinetDepth, x + kCabinetLength, room.y1});
  }
  place_some(plan, room, spots, random.integer(3, 6), FurnitureKind::cabinet, kCabinetHeight, random);
}

// The reception counter stands beside the straight line from the main exit
// into the building, so arriving and leaving crowds pass it, not queue at it.
void furnish_lobby(Plan& plan, const Rect& room, Random& random) {
  const double exit_y = (plan.main_exit.lo + plan.main_exit.hi) / 2;
  const double length = random.uniform(2.6, 3.4), depth = 0.8;
  bool placed = false;
  for (int attempt = 0; attempt < 40 && !placed; ++attempt) {
    const double x = random.uniform(room.x0 + 3.0, room.x1 - depth - 1.5);
    const double offset = random.uniform(1.8, 3.5);
    const double y = random.chance(0.5) ? exit_y + offset : exit_y - offset - length;
    placed = try_place(plan, room, {x, y, x + depth, y + length}, FurnitureKind::counter, kCounterHeight);
  }
  // Deterministic fallbacks keep the counter present for any seed.
  for (double y = room.y0 + 1.0; !placed && y + length < room.y1 - 1.0; y += 0.5)
    placed = try_place(plan, room, {room.x1 - 2.5, y, room.x1 - 2.5 + depth, y + length}, FurnitureKind::counter,
                       kCounterHeight);
  // A low waiting-area table.
  for (int attempt = 0; attempt < 20; ++attempt) {
    const double x = random.uniform(room.x0 + 1.5, room.x1 - 2.5), y = random.uniform(room.y0 + 1.0, room.y1 - 2.0);
    if (try_place(plan, room, {x, y, x + 1.2, y + 0.6}, FurnitureKind::table, kLowTableHeight)) break;
  }
}

Bands draw_bands(Random& random) {
  Bands b;
  b.office_s = random.uniform(4.8, 5.6);
  b.corridor_s = b.office_s + random.uniform(2.0, 2.4);
  b.meeting_s = b.corridor_s + random.uniform(5.8, 6.6);
  b.office_n = kDepth - random.uniform(4.8, 5.6);
  b.corridor_n = b.office_n - random.uniform(2.0, 2.4);
  b.meeting_n = b.corridor_n - random.uniform(5.8, 6.6);
  return b;
}

Plan make_plan(Random& random) {
  Plan plan;
  const Bands b = draw_bands(random);
  const double corner_width = random.uniform(4.5, 5.5), lobby_width = random.uniform(11.0, 13.0);

  const std::size_t south = add_wall(plan, true, 0, {0, kWidth}, true);
  const std::size_t east = add_wall(plan, false, kWidth, {0, kDepth}, true);
  const std::size_t north = add_wall(plan, true, kDepth, {0, kWidth}, true);
  const std::size_t west = add_wall(plan, false, 0, {0, kDepth}, true);
  std::size_t h[6];
  const double ys[6] = {b.office_s, b.corridor_s, b.meeting_s, b.meeting_n, b.corridor_n, b.office_n};
  for (int i = 0; i < 6; ++i) h[i] = add_wall(plan, true, ys[i], {0, kWidth});

  const std::vector<Row> rows = {
      {{0, b.office_s}, south, h[0], true, office_row_segments(random)},
      {{b.corridor_s, b.meeting_s}, h[1], h[2], false, meeting_row_segments(random, corner_width, lobby_width)},
      {{b.meeting_n, b.corridor_n}, h[3], h[4], true, meeting_row_segments(random, corner_width, lobby_width)},
      {{b.office_n, kDepth}, h[5], north, false, office_row_segments(random)}};
  for (const Row& row : rows) build_row_walls(plan, row, random);

  // The wall between lobby and open plan, with one door in each half.
  const Span middle{b.meeting_s, b.meeting_n};
  const std::size_t divider = add_wall(plan, false, lobby_width, middle);
  const double mid = (middle.lo + middle.hi) / 2, half = (middle.hi - middle.lo) / 2;
  const double d1 = middle.lo + random.uniform(0.3, 0.6) * half, d2 = mid + random.uniform(0.4, 0.7) * half;
  add_opening(plan, divider, {d1 - 0.6, d1 + 0.6});
  add_opening(plan, divider, {d2 - 0.6, d2 + 0.6});

  const double main_y = random.uniform(middle.lo + 2.0, middle.hi - 2.0);
  plan.main_exit = {main_y - 0.9, main_y + 0.9};
  add_opening(plan, west, plan.main_exit);
  const double side_y = (b.office_s + b.corridor_s) / 2;
  plan.side_exit = {side_y - 0.6, side_y + 0.6};
  add_opening(plan, east, plan.side_exit);

  // Furnish only now, when every opening's approach zone is known.
  for (const Row& row : rows) furnish_row(plan, row, random);
  furnish_open_plan(plan, interior({lobby_width, kWidth}, middle), random);
  furnish_lobby(plan, interior({0, lobby_width}, middle), random);
  return plan;
}

std::string numbered(const std::string& prefix, int n) {
  return prefix + (n < 10 ? "_0" : "_") + std::to_string(n);
}

// The solid pieces of a wall line: its extent, lengthened by half a wall at
// both ends so corners and T-junctions close, minus the openings.
void emit_wall(ModelBuilder& model, const WallLine& wall) {
  std::vector<Span> gaps = wall.openings;
  std::sort(gaps.begin(), gaps.end(), [](const Span& a, const Span& b) { return a.lo < b.lo; });
  double from = wall.extent.lo - kHalfWall;
  auto piece = [&](double lo, double hi) {
    if (hi - lo < kEps) return;
    if (wall.along_x)
      model.box({lo, wall.at - kHalfWall, 0}, {hi, wall.at + kHalfWall, kWallHeight});
    else
      model.box({wall.at - kHalfWall, lo, 0}, {wall.at + kHalfWall, hi, kWallHeight});
  };
  for (const Span& g : gaps) {
    piece(from, g.lo);
    from = std::max(from, g.hi);
  }
  piece(from, wall.extent.hi + kHalfWall);
}

void emit_walls(ModelBuilder& model, const Plan& plan) {
  const int material = model.material("wall", {0.92f, 0.90f, 0.85f});
  int outer = 0, inner = 0;
  for (const WallLine& wall : plan.walls) {
    model.begin_object(wall.outer ? numbered("wall_outer", outer++) : numbered("wall", inner++), material);
    emit_wall(model, wall);
  }
}

void emit_furniture(ModelBuilder& model, const Plan& plan) {
  const int material = model.material("furniture", {0.55f, 0.38f, 0.22f});
  int desks = 0, tables = 0, cabinets = 0;
  for (const Furniture& f : plan.furniture) {
    switch (f.kind) {
      case FurnitureKind::desk: model.begin_object(numbered("desk", desks++), material); break;
      case FurnitureKind::table: model.begin_object(numbered("table", tables++), material); break;
      case FurnitureKind::counter: model.begin_object("counter", material); break;
      case FurnitureKind::cabinet: model.begin_object(numbered("cabinet", cabinets++), material); break;
    }
    const Rect& r = f.footprint;
    model.box({r.x0, r.y0, 0}, {r.x1, r.y1, f.height});
  }
}

// Markers straddle the wall so they cover the whole depth of the opening.
void emit_exits(ModelBuilder& model, const Plan& plan) {
  const int material = model.material("exit", {0.1f, 0.8f, 0.2f});
  const double reach = kHalfWall + 0.2, z = 0.01;
  model.begin_object("exit_main", material);
  model.floor_rect({-reach, plan.main_exit.lo}, {reach, plan.main_exit.hi}, z);
  model.begin_object("exit_side", material);
  model.floor_rect({kWidth - reach, plan.side_exit.lo}, {kWidth + reach, plan.side_exit.hi}, z);
}

}  // namespace

void generate_building(ModelBuilder& model, Random& random) {
  const Plan plan = make_plan(random);
  const double overhang = 0.5;  // slab reaches past the outer walls
  model.begin_object("floor", model.material("floor", {0.55f, 0.55f, 0.58f}));
  model.box({-overhang, -overhang, -0.2}, {kWidth + overhang, kDepth + overhang, 0});
  emit_walls(model, plan);
  emit_furniture(model, plan);
  emit_exits(model, plan);
}

}  // namespace throng::assetgen
