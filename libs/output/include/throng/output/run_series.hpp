#pragma once
// The time series of a run, kept in memory as the recorder writes them, so
// that the plots drawn at the end of a run need not read its files back.

#include "throng/runtime/peak_density.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace throng::output {

struct RunSeries {
  std::string scene;
  std::optional<double> evacuation_time_s;
  // agents_over_time.csv: time_s, spawned, exited, stuck, remaining.
  std::vector<std::array<double, 5>> over_time;
  // exit_flow.csv: per row the time, then the mean flow [1/s] through each
  // exit since the row before.
  std::vector<std::string> exit_names;
  std::vector<std::vector<double>> exit_flow;
  // The peak local density over the recorded frames (every `density_stride`-th
  // of `density_frames`); density_frames = 0: none kept.
  runtime::PeakDensityGrid density;
  std::uint64_t density_frames = 0;
  std::uint64_t density_stride = 1;
};

}  // namespace throng::output
