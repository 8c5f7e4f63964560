#pragma once
// The peak local density over a run, per cell of the floor: at each sampled
// frame, a cell counts the agents within 1 m of its centre (÷ π m² for a
// density); it keeps the most it ever counted. Shared by the behaviour
// metrics (live, every recorded frame) and the density map (from
// trajectories.bin), so both report the same figures.

#include "throng/core/geometry.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace throng::runtime {

class PeakDensityGrid {
 public:
  static constexpr double kCountRadiusM = 1.0;  // [m]
  static constexpr double kHighDensity = 4.0;   // [1/m²] the congestion threshold of the area figure

  PeakDensityGrid() = default;
  // Cells of `cell_m` from box.min, enough to cover the box; the side
  // doubles until there are at most `max_cells`.
  PeakDensityGrid(const Aabb2& box, double cell_m, std::size_t max_cells);

  // One agent of the frame being sampled; end_frame() closes the frame.
  // A frame costs its agents, not the grid: only touched cells are reset.
  void count(double x, double y);
  void end_frame();

  double cell_m() const { return cell_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  Aabb2 box() const;  // the cells' box (whole cells from the given box's corner)
  // Per cell, row 0 at the lowest y: the most agents counted at once.
  const std::vector<std::uint32_t>& peak_counts() const { return peak_; }
  static double density_of(std::uint32_t count);  // [1/m²]
  double peak_per_m2() const;
  double area_above_m2(double density = kHighDensity) const;

 private:
  Vec2 origin_ = Vec2::Zero();
  double cell_ = 0.5;
  int columns_ = 0, rows_ = 0;
  std::vector<std::uint32_t> peak_, now_;
  std::vector<std::size_t> touched_;
};

}  // namespace throng::runtime
