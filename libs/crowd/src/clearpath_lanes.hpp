#pragma once
// ClearPath's search for the closest allowed velocity (Guy et al. 2009,
// §3.5), written once over a number type D: double for one agent (the
// scalar path) or std::experimental::native_simd<double> for K agents side
// by side (P-ClearPath's inter-agent SIMD, §4). Both perform the same IEEE
// operations in the same order on every lane and take every data-dependent
// decision as a mask, so a lane's answer is bit-identical to the scalar one.
//
// The search, per agent: visit the boundary line nearest the target, then
// every other line in index order (a fixed, shared order), skipping those
// whose distance bound exceeds the best found by more than kPruneSlack (no
// point on them can be as close). On each line the other pieces cut open
// intervals out of the reachable chord, and the closest allowed parameter
// is found without sorting them, by "pushing out" of the cuts from the
// target's parameter in each direction. The winner is the lexicographic
// minimum of (squared distance, line index). Every lane makes its own
// visiting decisions, exactly as the scalar path does, and loads the same
// line at the same step (but the first), so no data is shuffled. Only the
// schedule of the push-out's jumps depends on the other lanes, and its
// result does not (it is unique).
//
// This header is also compiled with -mavx2 (clearpath_simd.cpp): it holds
// no Eigen and no standard containers, so no inline function compiled for
// AVX2 can be merged by the linker into the scalar path.

#include <limits>

namespace throng::crowd::clearpath {

// Tolerances (all in m/s in velocity space; velocities are O(1) m/s).
// A velocity counts as allowed only if it is at least kMargin outside every
// piece, so touching a cone side never lets a collision through rounding.
inline constexpr double kMargin = 1e-9;
// Below this, a line is taken as parallel to a half-plane's boundary.
inline constexpr double kParallel = 1e-12;
// [(m/s)²] Squared distances on a line are never below its bound² by more
// than rounding (~1e-15 relative); a line beyond best + this cannot win.
inline constexpr double kPruneSlack = 1e-9;

// Operations on D that the kernel needs: specialised for double here and
// for the SIMD type in clearpath_simd.cpp.
template <class D>
struct Lane;

template <>
struct Lane<double> {
  using Mask = bool;
  static Mask mask(bool b) { return b; }
  static double select(bool m, double a, double b) { return m ? a : b; }
  static bool any(bool m) { return m; }
  static double sqrt(double x) { return __builtin_sqrt(x); }
  static double abs(double x) { return __builtin_fabs(x); }
};

template <class D>
struct PlaneOf {
  D px, py, nx, ny;  // a point of the boundary line, unit normal into the forbidden side
};

template <class D>
struct LineOf {
  PlaneOf<D> plane;
  D piece, index;  // the piece it bounds; piece·3 + plane, the tie-break
};

template <class D>
struct Interval {
  D lo, hi;
};

// A source of lanes provides (uniformly over its lanes):
//   using D;  int pieces(); int planes(j) (padded planes repeat plane 0);
//   PlaneOf<D> plane(j, k);
//   int steps(); D bound(step): the distance bound of each lane's line at
//     that step (step 0: its nearest line, ties by index; then line
//     step − 1 in index order), NaN where a lane has none at that step;
//   LineOf<D> line(step): that line;
//   D target_x(), target_y(), max_speed(), current_x(), current_y(),
//   max_change(); Mask limit_change(); D* cut_lo(); D* cut_hi() (scratch of pieces()).
namespace lanes {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

template <class D>
D dot(const D& ax, const D& ay, const D& bx, const D& by) {
  return ax * bx + ay * by;
}

// Parameters t of the line p + t·dir inside the disc (centre, radius); lo > hi when none.
template <class D>
Interval<D> chord(const D& px, const D& py, const D& dx, const D& dy, const D& cx, const D& cy, const D& radius) {
  using L = Lane<D>;
  const D rx = px - cx, ry = py - cy;
  const D b = dot(rx, ry, dx, dy);
  const D disc = b * b - dot(rx, ry, rx, ry) + radius * radius;
  const typename L::Mask meets = !(disc < 0);
  const D h = L::sqrt(L::select(meets, disc, D(0)));
  return {L::select(meets, -b - h, D(kInf)), L::select(meets, -b + h, D(-kInf))};
}

// The open interval of t for which p + t·dir lies inside piece j, widened
// by kMargin on both sides; (+inf, −inf) when empty or when `skip`.
template <class Src, class D>
void cut_of_piece(const Src& src, int j, const D& px, const D& py, const D& dx, const D& dy,
                  const typename Lane<D>::Mask& skip, D& cut_lo, D& cut_hi) {
  using L = Lane<D>;
  D lo(-kInf), hi(kInf);
  typename L::Mask empty = skip;
  for (int k = 0; k < src.planes(j); ++k) {
    const PlaneOf<D> h = src.plane(j, k);
    const D a = dot(px - h.px, py - h.py, h.nx, h.ny);
    const D b = dot(dx, dy, h.nx, h.ny);
    const typename L::Mask parallel = L::abs(b) < kParallel;
    empty = empty || (parallel && a <= 0);  // the whole line is on the allowed side
    const D t = -a / b;
    const typename L::Mask entering = !parallel && b > 0;
    const typename L::Mask leaving = !parallel && !(b > 0);
    lo = L::select(entering && lo < t, t, lo);
    hi = L::select(leaving && t < hi, t, hi);
  }
  const typename L::Mask cuts = !empty && lo < hi;
  cut_lo = L::select(cuts, lo - kMargin, D(kInf));
  cut_hi = L::select(cuts, hi + kMargin, D(-kInf));
}

// One jump each way out of cut j: up to its upper end if it holds `up`,
// down to its lower end if it holds `down` (the cuts are open, their ends
// allowed).
template <class D>
typename Lane<D>::Mask jump(D& up, D& down, const D& cut_lo, const D& cut_hi, const typename Lane<D>::Mask& live) {
  using L = Lane<D>;
  const typename L::Mask holds_up = live && cut_lo < up && up < cut_hi;
  const typename L::Mask holds_down = live && cut_lo < down && down < cut_hi;
  up = L::select(holds_up, cut_hi, up);
  down = L::select(holds_down, cut_lo, down);
  return holds_up || holds_down;
}

// Jumps until no cut holds either point: `up` becomes the first allowed
// parameter at or above it, `down` the last at or below (unique, whatever
// the order of the jumps). The cuts are scanned cyclically from `next`;
// the scan ends once every cut but the one last jumped out of (by any
// lane) has been passed without a jump.
template <class D>
void push_out(D& up, D& down, const D* cut_lo, const D* cut_hi, int cuts, int next, int passed,
              const typename Lane<D>::Mask& live) {
  using L = Lane<D>;
  for (int j = next; passed < cuts - 1; j = j + 1 == cuts ? 0 : j + 1)
    passed = L::any(jump(up, down, cut_lo[j], cut_hi[j], live)) ? 0 : passed + 1;
}

template <class D>
D squared_distance(const D& ax, const D& ay, const D& bx, const D& by) {
  const D dx = ax - bx, dy = ay - by;
  return dx * dx + dy * dy;
}

}  // namespace lanes

// The velocity (x, y) nearest the target that is allowed and reachable, on
// the lanes where the mask is set (Lemma 1: it lies on a boundary line).
template <class Src>
typename Lane<typename Src::D>::Mask search_lines(Src& src, typename Src::D& out_x, typename Src::D& out_y) {
  using D = typename Src::D;
  using L = Lane<D>;
  using M = typename L::Mask;
  using lanes::kInf;
  const D tx = src.target_x(), ty = src.target_y();
  const D zero(0);
  D best_d2(kInf), best_x(0), best_y(0), best_index(kInf);
  M found = L::mask(false);
  D* const cut_lo = src.cut_lo();
  D* const cut_hi = src.cut_hi();
  for (int step = 0; step < src.steps(); ++step) {
    const D bound = src.bound(step);
    const M visit = bound * bound <= best_d2 + kPruneSlack;
    if (!L::any(visit)) continue;
    const LineOf<D> line = src.line(step);
    const PlaneOf<D>& h = line.plane;
    const D dx = -h.ny, dy = h.nx;

    // The part of the line the agent can reach this step.
    Interval<D> reach = lanes::chord(h.px, h.py, dx, dy, zero, zero, src.max_speed());
    const Interval<D> change = lanes::chord(h.px, h.py, dx, dy, src.current_x(), src.current_y(), src.max_change());
    const M limit = src.limit_change();
    reach.lo = L::select(limit && reach.lo < change.lo, change.lo, reach.lo);
    reach.hi = L::select(limit && change.hi < reach.hi, change.hi, reach.hi);
    const M live = visit && reach.lo <= reach.hi;
    if (!L::any(live)) continue;

    // Steps 2–5: the other pieces' cuts (a point on this line is never
    // inside its own piece), then the nearest uncut parameter each way.
    const D wanted = lanes::dot(tx - h.px, ty - h.py, dx, dy);
    const D start = L::select(wanted < reach.lo, reach.lo, L::select(reach.hi < wanted, reach.hi, wanted));
    D up = start, down = start;  // the first pass of jumps is taken as the cuts are made
    int last_jump = -1;
    for (int j = 0; j < src.pieces(); ++j) {
      lanes::cut_of_piece(src, j, h.px, h.py, dx, dy, M(line.piece == D(j)), cut_lo[j], cut_hi[j]);
      if (L::any(lanes::jump(up, down, cut_lo[j], cut_hi[j], live))) last_jump = j;
    }
    if (last_jump >= 0) lanes::push_out(up, down, cut_lo, cut_hi, src.pieces(), 0, src.pieces() - 1 - last_jump, live);

    const M has_up = live && up <= reach.hi;
    const M has_down = live && down >= reach.lo;
    const D up_x = h.px + up * dx, up_y = h.py + up * dy;
    const D down_x = h.px + down * dx, down_y = h.py + down * dy;
    const D up_d2 = lanes::squared_distance(up_x, up_y, tx, ty);
    const D down_d2 = lanes::squared_distance(down_x, down_y, tx, ty);
    const M take_down = has_down && (!has_up || down_d2 <= up_d2);
    const D x = L::select(take_down, down_x, up_x), y = L::select(take_down, down_y, up_y);
    const D d2 = L::select(take_down, down_d2, up_d2);
    const M better = (has_up || has_down) && (d2 < best_d2 || (d2 == best_d2 && line.index < best_index));
    best_d2 = L::select(better, d2, best_d2);
    best_x = L::select(better, x, best_x);
    best_y = L::select(better, y, best_y);
    best_index = L::select(better, line.index, best_index);
    found = found || better;
  }
  out_x = best_x;
  out_y = best_y;
  return found;
}

// P-ClearPath's SIMD width: four doubles in an AVX2 register.
inline constexpr int kSimdLanes = 4;
// Agents with more pieces than this take the scalar path (the kernel's
// scratch lives on the stack).
inline constexpr int kMaxSimdPieces = 64;

// K agents with the same number of pieces, structure of arrays: element
// [item][lane] at item·kSimdLanes + lane. The SIMD kernel's interface; plain
// arrays so nothing but numbers crosses into the AVX2 translation unit.
struct LaneBatch {
  int pieces = 0;
  // [(piece·3 + plane)·4 + field][lane], fields px, py, nx, ny; a piece's
  // unused planes repeat its plane 0 (idempotent in every test).
  const double* planes = nullptr;
  const int* plane_count = nullptr;  // [piece]: the most planes in any lane
  const double* lane_planes = nullptr;  // [piece][lane]: the planes in use (its lines)
  double target_x[kSimdLanes], target_y[kSimdLanes];
  double max_speed[kSimdLanes], current_x[kSimdLanes], current_y[kSimdLanes], max_change[kSimdLanes];
  bool limit_change[kSimdLanes];
};

// The AVX2 kernel (clearpath_simd.cpp): search_lines() on each lane. Call
// only when simd_available() (pclearpath.hpp).
void simd_search(const LaneBatch& batch, double* x, double* y, bool* found);

}  // namespace throng::crowd::clearpath
