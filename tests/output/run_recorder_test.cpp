// The recorder as an observer of the runtime: the series it keeps in memory
// for the plots are what it writes to the run directory.
#include "throng/output/run_recorder.hpp"
#include "throng/output/trajectory_file.hpp"
#include "throng/scenario/scene.hpp"
#include "throng/scenario/scene_runtime.hpp"
#include "throng/scenario/scene_world.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace throng::output {
namespace {

std::filesystem::path scratch() {
  const auto dir = std::filesystem::temp_directory_path() / ("throng_recorder_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<std::vector<double>> csv_rows(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

// Two groups crossing an open square to two exits, recorded every 3rd step.
TEST(RunRecorder, SeriesInMemoryAreWhatTheFilesHold) {
  const auto dir = scratch();
  {
    std::ofstream(dir / "scene.toml") << R"(
[simulation]
max_steps = 400
[[profile]]
name = "p"
[[goal]]
name = "east"
box = [9, -2, 10, 2]
[[goal]]
name = "west"
box = [-10, -2, -9, 2]
[[spawner]]
profile = "p"
grid = { centre = [-3, 0], columns = 4, rows = 5, spacing = 0.8 }
exit = "east"
[[spawner]]
profile = "p"
grid = { centre = [3, 0], columns = 4, rows = 5, spacing = 0.8 }
exit = "west"
)";
  }
  const scenario::SceneSpec scene = scenario::read_scene(dir / "scene.toml");
  const auto world = scenario::prepare_world(scene);
  const auto sim = scenario::make_simulation(scene, *world);
  RunOutputOptions options;
  options.dir = dir / "run";
  options.every = 3;
  RunRecorder recorder(*sim, {scene.name, scene.file, {}}, options);
  sim->add_observer(recorder);
  while (!sim->finished()) sim->step();
  recorder.finish(1.0);
  const RunSeries& series = recorder.series();

  EXPECT_EQ(series.scene, scene.name);
  ASSERT_TRUE(series.evacuation_time_s);
  EXPECT_NEAR(*series.evacuation_time_s, sim->evacuation_time_s(), 1e-12);
  const auto over_time = csv_rows(options.dir / "agents_over_time.csv");
  ASSERT_EQ(series.over_time.size(), over_time.size());
  ASSERT_GT(over_time.size(), 5u);
  for (std::size_t i = 0; i < over_time.size(); ++i)
    for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(series.over_time[i][k], over_time[i][k]) << "row " << i;
  EXPECT_EQ(series.over_time.back()[2], 40.0);  // everyone out
  EXPECT_EQ(series.exit_names, (std::vector<std::string>{"east", "west"}));
  EXPECT_EQ(series.exit_flow, csv_rows(options.dir / "exit_flow.csv"));

  // The density grid counted every frame the trajectory file holds.
  const TrajectoryReader reader(options.dir / "trajectories.bin");
  EXPECT_EQ(series.density_frames, reader.frame_count());
  runtime::PeakDensityGrid again(reader.header().bounds, series.density.cell_m(), 16'000'000);
  for (std::uint64_t f = 0; f < reader.frame_count(); ++f) {
    for (const TrajectorySample& s : reader.frame(f).agents) again.count(s.x, s.y);
    again.end_frame();
  }
  EXPECT_EQ(series.density.peak_counts(), again.peak_counts());
  EXPECT_GT(series.density.peak_per_m2(), 0.5);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace throng::output
