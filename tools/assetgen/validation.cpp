// The geometry of the validation tests: RiMEA 3.0 component tests 1, 6, 10,
// 11 and 12, a door-flow series and a counterflow corridor
// (scenes/validation/ runs them).
//
// Every clear width is exact: walls (0.25 m thick, 2.5 m high) stand outside
// the stated walkable rectangles. The floor reaches under the walls to their
// outer faces and, past exit openings, onto small aprons. The bake closes the
// floor on its 0.5 m sampling grid, which starts at the model's minimum
// corner; every model has its south-west outer wall corner at (-0.25, -0.25),
// so floor edges at -0.25 + 0.5 k are borders exactly where they are drawn.
// Exit markers (`exit_*`) start at the inner face of an exit opening, so an
// agent leaves when its centre crosses the doorway line.

#include "generators.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace throng::assetgen {

namespace {

constexpr double kWallHeight = 2.5;
constexpr double kOuter = 0.25;      // outer walls, outside the clear area
constexpr double kPartition = 0.2;   // rimea-10's walls between rooms and along its corridor
constexpr double kGridOrigin = -0.25, kGrid = 0.5;  // the bake's default sampling grid (see above)
constexpr double kMarkerZ = 0.01;

struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
struct Span {
  double lo = 0, hi = 0;
};
struct Exit {
  std::string name;
  Rect area;
};

struct Layout {
  std::vector<Rect> floors, walls;
  std::vector<Exit> exits;

  // A wall band y in [y0, y1] from x0 to x1, leaving the openings (along x) out.
  void wall_along_x(double y0, double y1, double x0, double x1, std::vector<Span> openings = {}) {
    for (const Span& s : pieces(x0, x1, std::move(openings))) walls.push_back({s.lo, y0, s.hi, y1});
  }
  // A wall band x in [x0, x1] from y0 to y1, leaving the openings (along y) out.
  void wall_along_y(double x0, double x1, double y0, double y1, std::vector<Span> openings = {}) {
    for (const Span& s : pieces(y0, y1, std::move(openings))) walls.push_back({x0, s.lo, x1, s.hi});
  }

 private:
  static std::vector<Span> pieces(double lo, double hi, std::vector<Span> openings) {
    std::sort(openings.begin(), openings.end(), [](const Span& a, const Span& b) { return a.lo < b.lo; });
    std::vector<Span> out;
    for (const Span& o : openings) {
      if (o.lo > lo) out.push_back({lo, o.lo});
      lo = std::max(lo, o.hi);
    }
    if (hi > lo) out.push_back({lo, hi});
    return out;
  }
};

// A wall block whose top is a steep ridge (67°) rather than flat: a flat top
// of a long wall gathers enough of the bake's floor samples to be taken for
// a floor level of its own.
void ridged_wall(ModelBuilder& model, const Rect& r) {
  const bool along_x = r.x1 - r.x0 >= r.y1 - r.y0;
  // Local frame: u along the wall, v across it; swapping axes mirrors, so
  // the winding is reversed to keep faces counter-clockwise from outside.
  const double u0 = along_x ? r.x0 : r.y0, u1 = along_x ? r.x1 : r.y1;
  const double v0 = along_x ? r.y0 : r.x0, v1 = along_x ? r.y1 : r.x1;
  const double vm = (v0 + v1) / 2, eave = kWallHeight - 1.2 * (v1 - v0);
  auto at = [&](double u, double v, double z) { return along_x ? P3{u, v, z} : P3{v, u, z}; };
  auto tri = [&](P3 a, P3 b, P3 c) {
    if (along_x)
      model.triangle(a, b, c);
    else
      model.triangle(a, c, b);
  };
  auto quad = [&](P3 a, P3 b, P3 c, P3 d) {
    tri(a, b, c);
    tri(a, c, d);
  };
  const P3 a0 = at(u0, v0, 0), b0 = at(u1, v0, 0), c0 = at(u1, v1, 0), d0 = at(u0, v1, 0);
  const P3 ae = at(u0, v0, eave), be = at(u1, v0, eave), ce = at(u1, v1, eave), de = at(u0, v1, eave);
  const P3 ar = at(u0, vm, kWallHeight), br = at(u1, vm, kWallHeight);
  quad(a0, d0, c0, b0);  // bottom
  quad(a0, b0, be, ae);
  quad(c0, d0, de, ce);
  quad(ae, be, br, ar);  // the ridge's two slopes
  quad(ce, de, ar, br);
  quad(d0, a0, ae, de);  // the ends
  tri(de, ae, ar);
  quad(b0, c0, ce, be);
  tri(be, ce, br);
}

bool on_grid(double v) {
  const double k = (v - kGridOrigin) / kGrid;
  return std::abs(k - std::round(k)) < 1e-9;
}

ModelBuilder build(const Layout& layout) {
  ModelBuilder model;
  model.begin_object("floor", model.material("floor", {0.55f, 0.55f, 0.58f}));
  for (const Rect& f : layout.floors) {
    if (!on_grid(f.x0) || !on_grid(f.y0) || !on_grid(f.x1) || !on_grid(f.y1))
      throw std::logic_error("validation model: a floor edge is off the bake's 0.5 m grid");
    model.box({f.x0, f.y0, -0.1}, {f.x1, f.y1, 0});
  }
  const int wall = model.material("wall", {0.92f, 0.90f, 0.85f});
  int n = 0;
  for (const Rect& w : layout.walls) {
    model.begin_object("wall_" + std::string(n < 10 ? "0" : "") + std::to_string(n), wall);
    ++n;
    ridged_wall(model, w);
  }
  const int exit = model.material("exit", {0.1f, 0.8f, 0.2f});
  for (const Exit& e : layout.exits) {
    model.begin_object(e.name, exit);
    model.floor_rect({e.area.x0, e.area.y0}, {e.area.x1, e.area.y1}, kMarkerZ);
  }
  return model;
}

// Test 1: x in [0, 42], y in [0, 2], closed at x = 0, open at x = 42 onto
// 0.75 m more corridor where the marker lies.
Layout corridor() {
  Layout l;
  const double end = 42.75;
  l.floors = {{-kOuter, -kOuter, end, 2 + kOuter}};
  l.wall_along_x(-kOuter, 0, -kOuter, end);
  l.wall_along_x(2, 2 + kOuter, -kOuter, end);
  l.wall_along_y(-kOuter, 0, 0, 2);
  l.exits = {{"exit_end", {42, 0, end, 2}}};
  return l;
}

// Test 6: the corridor y in [0, 2] turns left into x in [10, 12] up to
// y = 12; the inner walls stand inside the block x in [0, 10], y in [2, 12].
Layout corner() {
  Layout l;
  const double top = 12.75;  // the vertical leg runs 0.75 m past the exit line
  l.floors = {{-kOuter, -kOuter, 12 + kOuter, 2 + kOuter}, {10 - kOuter, 2 + kOuter, 12 + kOuter, top}};
  l.wall_along_x(-kOuter, 0, -kOuter, 12 + kOuter);
  l.wall_along_y(12, 12 + kOuter, 0, top);
  l.wall_along_y(-kOuter, 0, 0, 2);
  l.wall_along_x(2, 2 + kOuter, -kOuter, 10);
  l.wall_along_y(10 - kOuter, 10, 2 + kOuter, top);
  l.exits = {{"exit_top", {10, 12, 12, top}}};
  return l;
}

// Test 10: the corridor x in [0, 18], y in [5, 6], closed at x = 0, its east
// end the secondary exit (1 m). Rooms 5 m deep: south row y in [0, 5],
// rooms 1-6 on a 3 m pitch from x = 0; north row y in [6, 11], rooms 7-8 on
// [0, 3] and [3, 6], then the main exit, a 1.2 m gap in the corridor's north
// wall at x in [6.0, 7.2] opening on a passage that leads outside, then
// rooms 9-12 on a 2.7 m pitch over [7.2, 18] (six 3 m rooms and the exit do
// not fit in 18 m). Walls between rooms are 0.2 m, centred on the pitch
// lines; the corridor, passage and exit walls stand outside their clear
// widths. Each room has a 0.9 m door centred on its clear width.
Layout exit_allocation() {
  Layout l;
  const double east = 18, north_y = 11;
  l.floors = {{-kOuter, -kOuter, east + kOuter, north_y + kOuter}, {east + kOuter, 4.25, 19.75, 6.75}};
  l.wall_along_x(-kOuter, 0, -kOuter, east + kOuter);
  l.wall_along_x(north_y, north_y + kOuter, -kOuter, east + kOuter, {{6.0, 7.2}});
  l.wall_along_y(-kOuter, 0, 0, north_y);
  l.wall_along_y(east, east + kOuter, 0, north_y, {{5, 6}});

  // Clear x spans of the rooms, west to east; the gaps between them are walls.
  const std::vector<Span> south = {{0, 2.9}, {3.1, 5.9}, {6.1, 8.9}, {9.1, 11.9}, {12.1, 14.9}, {15.1, 18}};
  const std::vector<Span> north = {{0, 2.9}, {3.1, 5.8}, {7.4, 9.8}, {10.0, 12.5}, {12.7, 15.2}, {15.4, 18}};
  auto doors = [](const std::vector<Span>& rooms) {
    std::vector<Span> out;
    for (const Span& r : rooms) out.push_back({(r.lo + r.hi) / 2 - 0.45, (r.lo + r.hi) / 2 + 0.45});
    return out;
  };
  for (std::size_t i = 1; i < south.size(); ++i) l.wall_along_y(south[i - 1].hi, south[i].lo, 0, 5 - kPartition);
  for (std::size_t i = 1; i < north.size(); ++i) {
    if (i == 2) {  // the passage x in [6.0, 7.2], walled on both sides
      l.wall_along_y(north[1].hi, 6.0, 6, north_y);
      l.wall_along_y(7.2, north[2].lo, 6, north_y);
    } else {
      l.wall_along_y(north[i - 1].hi, north[i].lo, 6 + kPartition, north_y);
    }
  }
  std::vector<Span> north_openings = doors(north);
  north_openings.push_back({6.0, 7.2});
  l.wall_along_x(5 - kPartition, 5, 0, east, doors(south));
  l.wall_along_x(6, 6 + kPartition, 0, east, north_openings);
  l.exits = {{"exit_main", {6.0, 6, 7.2, 7}}, {"exit_secondary", {east, 5, east + 1, 6}}};
  return l;
}

// Test 11: a room x in [0, 30], y in [0, 20], two 1 m exits in the top
// wall, each onto an apron 2.5 x 1.5 m.
Layout exit_choice() {
  Layout l;
  const double top = 20 + kOuter;
  l.floors = {{-kOuter, -kOuter, 30 + kOuter, top}, {20.25, top, 22.75, 21.75}, {26.25, top, 28.75, 21.75}};
  l.wall_along_x(-kOuter, 0, -kOuter, 30 + kOuter);
  l.wall_along_x(20, top, -kOuter, 30 + kOuter, {{21, 22}, {27, 28}});
  l.wall_along_y(-kOuter, 0, 0, 20);
  l.wall_along_y(30, 30 + kOuter, 0, 20);
  l.exits = {{"exit_near", {21, 20, 22, 21}}, {"exit_far", {27, 20, 28, 21}}};
  return l;
}

// Test 12: room A x in [0, 10] -> corridor x in [10, 15], y in [4.5, 5.5]
// (its walls run the corridor's full length, through the rooms' walls) ->
// room B x in [15, 25] -> a 1 m exit at x = 25 onto an apron.
Layout bottleneck() {
  Layout l;
  l.floors = {{-kOuter, -kOuter, 10 + kOuter, 10 + kOuter},
              {10 + kOuter, 4.25, 15 - kOuter, 5.75},
              {15 - kOuter, -kOuter, 25 + kOuter, 10 + kOuter},
              {25 + kOuter, 3.75, 26.75, 6.25}};
  const Span door{4.5, 5.5};
  for (const double x0 : {0.0, 15.0}) {
    l.wall_along_x(-kOuter, 0, x0 - kOuter, x0 + 10 + kOuter);
    l.wall_along_x(10, 10 + kOuter, x0 - kOuter, x0 + 10 + kOuter);
  }
  l.wall_along_y(-kOuter, 0, 0, 10);
  l.wall_along_y(10, 10 + kOuter, 0, 10, {door});
  l.wall_along_y(15 - kOuter, 15, 0, 10, {door});
  l.wall_along_y(25, 25 + kOuter, 0, 10, {door});
  l.wall_along_x(4.5 - kOuter, 4.5, 10, 15);
  l.wall_along_x(5.5, 5.5 + kOuter, 10, 15);
  l.exits = {{"exit_b", {25, 4.5, 26, 5.5}}};
  return l;
}

// Door flow: a room x in [0, 8], y in [0, 8]; a door of `width` centred in
// its east wall (x in [8, 8.25]) onto an open area up to x = 16, whose far
// strip x in [15.5, 16] is the exit.
Layout door_flow(double width) {
  Layout l;
  l.floors = {{-kOuter, -kOuter, 16 + kOuter, 8 + kOuter}};
  l.wall_along_x(-kOuter, 0, -kOuter, 16 + kOuter);
  l.wall_along_x(8, 8 + kOuter, -kOuter, 16 + kOuter);
  l.wall_along_y(-kOuter, 0, 0, 8);
  l.wall_along_y(8, 8 + kOuter, 0, 8, {{4 - width / 2, 4 + width / 2}});
  l.wall_along_y(16, 16 + kOuter, 0, 8);
  l.exits = {{"exit_out", {15.5, 0, 16, 8}}};
  return l;
}

// Counterflow: two rooms x in [0, 8] and [28, 36], y in [0, 8], joined by a
// corridor x in [8, 28], y in [3, 5] (2 m wide, 20 m long). Each room's far
// strip is an exit: exit_west x in [0, 0.5], exit_east x in [35.5, 36].
Layout counterflow() {
  Layout l;
  l.floors = {{-kOuter, -kOuter, 8 + kOuter, 8 + kOuter},
              {8 + kOuter, 3 - kOuter, 28 - kOuter, 5 + kOuter},
              {28 - kOuter, -kOuter, 36 + kOuter, 8 + kOuter}};
  const Span mouth{3, 5};
  for (const double x0 : {0.0, 28.0}) {
    l.wall_along_x(-kOuter, 0, x0 - kOuter, x0 + 8 + kOuter);
    l.wall_along_x(8, 8 + kOuter, x0 - kOuter, x0 + 8 + kOuter);
  }
  l.wall_along_y(-kOuter, 0, 0, 8);
  l.wall_along_y(8, 8 + kOuter, 0, 8, {mouth});
  l.wall_along_y(28 - kOuter, 28, 0, 8, {mouth});
  l.wall_along_y(36, 36 + kOuter, 0, 8);
  l.wall_along_x(3 - kOuter, 3, 8 + kOuter, 28 - kOuter);
  l.wall_along_x(5, 5 + kOuter, 8 + kOuter, 28 - kOuter);
  l.exits = {{"exit_west", {0, 0, 0.5, 8}}, {"exit_east", {35.5, 0, 36, 8}}};
  return l;
}

}  // namespace

std::vector<NamedModel> generate_validation() {
  std::vector<NamedModel> out;
  out.push_back({"rimea-01-corridor.glb", build(corridor())});
  out.push_back({"rimea-06-corner.glb", build(corner())});
  out.push_back({"rimea-10-exits.glb", build(exit_allocation())});
  out.push_back({"rimea-11-choice.glb", build(exit_choice())});
  out.push_back({"rimea-12-bottleneck.glb", build(bottleneck())});
  out.push_back({"counterflow-corridor.glb", build(counterflow())});
  for (const int cm : {80, 100, 120, 140, 160})
    out.push_back({"door-flow-" + std::string(cm < 100 ? "0" : "") + std::to_string(cm) + ".glb",
                   build(door_flow(cm / 100.0))});
  return out;
}

}  // namespace throng::assetgen
