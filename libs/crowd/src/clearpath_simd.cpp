// P-ClearPath's inter-agent SIMD kernel (Guy et al. 2009, §4), compiled
// with -mavx2: the kernel of clearpath_lanes.hpp on four agents at once,
// one per lane of native_simd<double>. Only numbers cross this file's
// interface, and everything in it is either internal or specific to the
// SIMD type, so no AVX2 code can stand in for scalar code at link time
// (see clearpath_lanes.hpp).

#include "clearpath_lanes.hpp"

#include <experimental/simd>
#include <limits>

namespace throng::crowd::clearpath {

namespace stdx = std::experimental;
using Simd = stdx::native_simd<double>;
static_assert(Simd::size() == kSimdLanes, "P-ClearPath expects four doubles per AVX2 register");

template <>
struct Lane<Simd> {
  using Mask = Simd::mask_type;
  static Mask mask(bool b) { return Mask(b); }
  static Simd select(const Mask& m, const Simd& a, const Simd& b) {
    Simd r = b;
    stdx::where(m, r) = a;
    return r;
  }
  static bool any(const Mask& m) { return stdx::any_of(m); }
  static Simd sqrt(const Simd& x) { return stdx::sqrt(x); }
  static Simd abs(const Simd& x) { return stdx::abs(x); }
};

namespace {

Simd load(const double* p) { return Simd(p, stdx::element_aligned); }

// One batch of agents as the kernel's source of lanes.
class BatchSource {
 public:
  using D = Simd;

  BatchSource(const LaneBatch& batch, Simd* cut_lo, Simd* cut_hi, Simd* bound)
      : batch_(batch), cut_lo_(cut_lo), cut_hi_(cut_hi), bound_(bound) {}

  int pieces() const { return batch_.pieces; }
  int planes(int j) const { return batch_.plane_count[j]; }
  PlaneOf<Simd> plane(int j, int k) const {
    const double* p = batch_.planes + (3 * j + k) * 4 * kSimdLanes;
    return {load(p), load(p + kSimdLanes), load(p + 2 * kSimdLanes), load(p + 3 * kSimdLanes)};
  }

  // Each line's bound (|target − point|·normal, as boundary_lines computes
  // it; NaN where a lane has no such line), and each lane's nearest line
  // (NaN bounds last, ties to the lower index), taken out of the index order.
  void rank_lines() {
    const Simd tx = target_x(), ty = target_y();
    Simd nearest_key(0), nearest_slot(0);
    nearest_bound_ = kNoLine;
    Simd::mask_type found(false);
    for (int j = 0; j < pieces(); ++j) {
      const Simd in_use = load(batch_.lane_planes + j * kSimdLanes);
      for (int k = 0; k < 3; ++k) {
        Simd& bound = bound_[3 * j + k];
        if (k >= planes(j)) {
          bound = kNoLine;
          continue;
        }
        const PlaneOf<Simd> h = plane(j, k);
        bound = stdx::abs(lanes::dot(tx - h.px, ty - h.py, h.nx, h.ny));
        const Simd::mask_type line = Simd(k) < in_use;
        bound = Lane<Simd>::select(line, bound, Simd(kNoLine));
        const Simd key = Lane<Simd>::select(bound == bound, bound, Simd(lanes::kInf));
        const Simd::mask_type nearer = line && (!found || key < nearest_key);
        nearest_key = Lane<Simd>::select(nearer, key, nearest_key);
        nearest_slot = Lane<Simd>::select(nearer, Simd(3 * j + k), nearest_slot);
        nearest_bound_ = Lane<Simd>::select(nearer, bound, nearest_bound_);
        found = found || line;
      }
    }
    for (std::size_t l = 0; l < kSimdLanes; ++l) {
      nearest_[l] = static_cast<int>(nearest_slot[l]);
      if (found[l]) bound_[nearest_[l]][l] = kNoLine;  // visited first
    }
  }

  int steps() const { return 1 + 3 * batch_.pieces; }
  Simd bound(int step) const { return step == 0 ? nearest_bound_ : bound_[step - 1]; }
  LineOf<Simd> line(int step) const {
    if (step > 0) return {plane((step - 1) / 3, (step - 1) % 3), Simd((step - 1) / 3), Simd(step - 1)};
    const auto field = [&](int f) {  // each lane's own nearest line: a gather
      return Simd([&](auto lane) { return batch_.planes[(nearest_[lane] * 4 + f) * kSimdLanes + lane]; });
    };
    return {{field(0), field(1), field(2), field(3)},
            Simd([&](auto lane) { return static_cast<double>(nearest_[lane] / 3); }),
            Simd([&](auto lane) { return static_cast<double>(nearest_[lane]); })};
  }

  Simd target_x() const { return load(batch_.target_x); }
  Simd target_y() const { return load(batch_.target_y); }
  Simd max_speed() const { return load(batch_.max_speed); }
  Simd current_x() const { return load(batch_.current_x); }
  Simd current_y() const { return load(batch_.current_y); }
  Simd max_change() const { return load(batch_.max_change); }
  Simd::mask_type limit_change() const { return Simd::mask_type(batch_.limit_change, stdx::element_aligned); }
  Simd* cut_lo() const { return cut_lo_; }
  Simd* cut_hi() const { return cut_hi_; }

 private:
  static constexpr double kNoLine = std::numeric_limits<double>::quiet_NaN();
  const LaneBatch& batch_;
  Simd* cut_lo_;
  Simd* cut_hi_;
  Simd* bound_;  // [piece·3 + plane]
  Simd nearest_bound_;
  int nearest_[kSimdLanes] = {};
};

}  // namespace

void simd_search(const LaneBatch& batch, double* x, double* y, bool* found) {
  Simd cut_lo[kMaxSimdPieces], cut_hi[kMaxSimdPieces], bound[3 * kMaxSimdPieces];
  BatchSource source(batch, cut_lo, cut_hi, bound);
  source.rank_lines();
  Simd vx, vy;
  search_lines(source, vx, vy).copy_to(found, stdx::element_aligned);
  vx.copy_to(x, stdx::element_aligned);
  vy.copy_to(y, stdx::element_aligned);
}

}  // namespace throng::crowd::clearpath
