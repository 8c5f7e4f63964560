#pragma once
#include "throng/runtime/simulation.hpp"

#include <filesystem>

namespace throng::app {

// Writes the plan view of the run's current state as a PNG.
// `view`: the part to show (default: the whole scene).
void write_run_picture(const runtime::Simulation& sim, const std::filesystem::path& path, int max_size = 1600,
                       const Aabb2* view = nullptr);

}  // namespace throng::app
