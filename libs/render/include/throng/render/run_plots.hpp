#pragma once
// The pictures a crowd analyst looks at after a run, as PNG: the density heat
// map over the whole run, the evacuation curve (agents remaining over time)
// and the flow through each exit over time.

#include "throng/core/geometry.hpp"
#include "throng/output/run_series.hpp"

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace throng::render {

struct RunPlotFiles {
  std::vector<std::filesystem::path> written;  // the PNGs made
  double area_above_4_m2 = 0;                  // [m²] where the peak density exceeded 4 /m²
  double peak_density_per_m2 = 0;
};

// Reads RUN_DIR's trajectories.bin (density map; skipped when absent),
// agents_over_time.csv (evacuation curve) and exit_flow.csv (exit flow) and
// writes density_map.png, evacuation_curve.png and exit_flow.png into
// `out_dir`. Throws InputError naming a file that exists but cannot be read,
// or when out_dir cannot be written; when none of the inputs exists.
// `walls`: drawn over the density map when given (the navmesh's walls).
RunPlotFiles write_run_plots(const std::filesystem::path& run_dir, const std::filesystem::path& out_dir,
                             std::span<const Segment2> walls = {});

// The same plots from a run's series kept in memory (the recorder's), as
// `throng run` draws them when it ends; a plot whose series is empty is skipped.
RunPlotFiles write_run_plots(const output::RunSeries& series, const std::filesystem::path& out_dir,
                             std::span<const Segment2> walls = {});

}  // namespace throng::render
