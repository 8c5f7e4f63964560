#include "throng/core/error.hpp"
#include "throng/render/chart.hpp"
#include "throng/render/colormap.hpp"
#include "throng/render/run_plots.hpp"
#include "throng/output/trajectory_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <unistd.h>

namespace throng::render {
namespace {

namespace fs = std::filesystem;
using output::TrajectoryFrame;

// A run directory written by hand in the formats of run_output.cpp.
class RunPlots : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("throng_run_plots_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "run");
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path run() const { return dir_ / "run"; }
  fs::path out() const { return dir_ / "plots"; }

  void write_text(const std::string& name, const std::string& text) const { std::ofstream(run() / name) << text; }

  // A 20 × 10 m floor. Frame 0: 20 agents at (5, 5); frame 1: the same 20 at
  // (10, 5). Both frames: 10 more agents at (15, 5).
  void write_trajectories() const {
    output::TrajectoryHeader header;
    header.scene = "tiny";
    header.bounds.add(Vec2(0, 0));
    header.bounds.add(Vec2(20, 10));
    output::TrajectoryWriter writer(run() / "trajectories.bin", header);
    for (int f = 0; f < 2; ++f) {
      TrajectoryFrame frame;
      frame.frame = frame.step = static_cast<std::uint64_t>(f);
      frame.time_s = f;
      for (std::uint32_t id = 0; id < 30; ++id) {
        const float x = id < 20 ? (f == 0 ? 5.0f : 10.0f) : 15.0f;
        frame.agents.push_back({id, x, 5.0f, 0.0f, 1.0f, 0.0f});
      }
      writer.write(frame);
    }
    output::TrajectoryFooter footer;
    for (std::uint32_t id = 0; id < 30; ++id) footer.agents.push_back({id, 0, 0.25f, 1.34f, 0, 1, 0, output::AgentFate::exited});
    footer.exit_names = {"north"};
    writer.finish(footer);
  }
  void write_time_series() const {
    write_text("agents_over_time.csv",
               "time_s,spawned,exited,stuck,remaining\n0.00,30,0,0,30\n1.00,30,5,0,25\n2.00,30,30,0,0\n");
    // North takes 2 persons/s for the first 10 s, south 3 persons/s after.
    std::string flow = "time_s,north,south\n0.00,0.000,0.000\n";
    for (int t = 1; t <= 20; ++t) flow += std::to_string(t) + (t <= 10 ? ".00,2.000,0.000\n" : ".00,0.000,3.000\n");
    write_text("exit_flow.csv", flow);
    write_text("summary.json", R"({"scene": "tiny", "evacuation_time_s": 2.0})");
  }

  fs::path dir_;
};

int count_colour(const Image& image, Rgba colour, int tolerance = 0) {
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const Rgba c = image.at(x, y);
      bool same = true;
      for (int k = 0; k < 3; ++k) same = same && std::abs(c[k] - colour[k]) <= tolerance;
      n += same;
    }
  return n;
}

TEST_F(RunPlots, WritesTheThreePlots) {
  write_trajectories();
  write_time_series();
  const RunPlotFiles files = write_run_plots(run(), out());
  ASSERT_EQ(files.written.size(), 3u);
  for (const char* name : {"density_map.png", "evacuation_curve.png", "exit_flow.png"})
    EXPECT_TRUE(fs::exists(out() / name)) << name;

  // Each cluster position covers the 12 cells (0.5 m) whose centres lie
  // within 1 m of it: 20 agents / π m² = 6.4 /m² > 4 there. The cluster of
  // 10 (3.2 /m²) stays below. Two positions: 24 cells, 6 m².
  EXPECT_DOUBLE_EQ(files.area_above_4_m2, 6.0);
  EXPECT_NEAR(files.peak_density_per_m2, 20 / std::numbers::pi, 1e-9);

  const Image density = read_png(out() / "density_map.png");
  const double scale_max = 7;  // the colour scale ends at the next whole number above the peak
  EXPECT_GT(count_colour(density, viridis(20 / std::numbers::pi / scale_max)), 500);
  EXPECT_GT(count_colour(density, viridis(10 / std::numbers::pi / scale_max)), 200);
  EXPECT_GT(density.width, density.height);  // the 20 × 10 m floor, square pixels

  const Image evacuation = read_png(out() / "evacuation_curve.png");
  EXPECT_GT(count_colour(evacuation, chart_palette(0), 10), 300);  // remaining
  EXPECT_GT(count_colour(evacuation, chart_palette(2), 10), 300);  // exited
  const Image flow = read_png(out() / "exit_flow.png");
  EXPECT_GT(count_colour(flow, chart_palette(0), 10), 300);  // north
  EXPECT_GT(count_colour(flow, chart_palette(1), 10), 300);  // south
}

TEST_F(RunPlots, PeakIsTakenOverFramesNotSummed) {
  write_trajectories();
  // 20 at (5, 5) and 20 at (10, 5) never meet: no cell sees more than 20.
  const RunPlotFiles files = write_run_plots(run(), out());
  EXPECT_LT(files.peak_density_per_m2, 21 / std::numbers::pi);
  ASSERT_EQ(files.written.size(), 1u);
  EXPECT_EQ(files.written[0].filename(), "density_map.png");
}

TEST_F(RunPlots, MissingInputsAreSkipped) {
  write_time_series();
  fs::remove(run() / "exit_flow.csv");
  const RunPlotFiles files = write_run_plots(run(), out());
  ASSERT_EQ(files.written.size(), 1u);
  EXPECT_EQ(files.written[0], out() / "evacuation_curve.png");
  EXPECT_FALSE(fs::exists(out() / "density_map.png"));
  EXPECT_EQ(files.area_above_4_m2, 0);
}

TEST_F(RunPlots, NothingToPlotIsAnInputError) {
  EXPECT_THROW(write_run_plots(run(), out()), InputError);
  EXPECT_THROW(write_run_plots(dir_ / "nowhere", out()), InputError);
}

TEST_F(RunPlots, MalformedFilesAreInputErrorsNamingThem) {
  write_text("agents_over_time.csv", "time_s,spawned,exited,stuck,remaining\n0.00,30,0,0,30\n1.00,30,abc,0,25\n");
  try {
    write_run_plots(run(), out());
    ADD_FAILURE() << "no error for a malformed CSV";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), run() / "agents_over_time.csv");
    EXPECT_EQ(e.line(), 3);
  }
  write_text("agents_over_time.csv", "time_s,spawned\n0.00,30\n");  // no 'remaining'
  EXPECT_THROW(write_run_plots(run(), out()), InputError);
  write_text("agents_over_time.csv", "time_s,spawned,exited,stuck,remaining\n0.00,30,0,0\n");  // short row
  EXPECT_THROW(write_run_plots(run(), out()), InputError);
  fs::remove(run() / "agents_over_time.csv");

  write_text("exit_flow.csv", "when,north\n0,0\n");
  EXPECT_THROW(write_run_plots(run(), out()), InputError);
  fs::remove(run() / "exit_flow.csv");

  write_text("trajectories.bin", "not a trajectory file");
  EXPECT_THROW(write_run_plots(run(), out()), InputError);
  fs::remove(run() / "trajectories.bin");

  write_time_series();
  write_text("summary.json", "{\"scene\": ");
  EXPECT_THROW(write_run_plots(run(), out()), InputError);
}

TEST_F(RunPlots, UnwritableOutputDirectoryIsAnInputError) {
  write_time_series();
  EXPECT_THROW(write_run_plots(run(), run() / "summary.json" / "plots"), InputError);
}

}  // namespace
}  // namespace throng::render
