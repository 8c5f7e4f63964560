// End-to-end tests of `throng render` and `throng run --frames`: frames of a
// finished evacuation with real content, the plots, a video through ffmpeg,
// and bad input as one error line.
#include "expect_error.hpp"
#include "model_files.hpp"
#include "run_program.hpp"

#include "throng/render/frame_check.hpp"
#include "throng/render/image.hpp"
#include "throng/output/trajectory_file.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <unistd.h>

namespace throng::test {
namespace {

const std::string kEvacuation = std::string(THRONG_SOURCE_DIR) + "/scenes/evacuation.toml";

RunResult throng(const std::vector<std::string>& args) { return run_program(THRONG_EXE, args); }

const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = scratch_dir("render_" + std::to_string(getpid()));
  return dir;
}
std::string cache_dir() { return (work_dir() / "cache").string(); }

// A 30-agent evacuation to the end, a frame every 10 steps; made once per process.
const std::filesystem::path& finished_run() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = work_dir() / "run";
    const RunResult r = throng({"-q", "run", kEvacuation, "-o", d.string(), "--cache", cache_dir(), "--agents", "30",
                                "--every", "10"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return d;
  }();
  return dir;
}

std::size_t count_frames(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().starts_with("frame_") && e.path().extension() == ".png") ++n;
  return n;
}

TEST(Render, FramesOfAFinishedRunShowTheMovingCrowd) {
  const std::filesystem::path run = finished_run();
  const std::filesystem::path frames = run / "frames-small";
  const RunResult r = throng({"-q", "render", run.string(), "-o", frames.string(), "--size", "320x180", "--every", "3",
                              "--cache", cache_dir()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  const output::TrajectoryReader reader(run / "trajectories.bin");
  const std::size_t expected = (reader.frame_count() + 2) / 3;
  ASSERT_GE(expected, 3u);
  EXPECT_EQ(count_frames(frames), expected);
  const render::Image first = render::read_png(frames / "frame_000000.png");
  const render::Image second = render::read_png(frames / "frame_000001.png");
  EXPECT_EQ(first.width, 320);
  EXPECT_EQ(first.height, 180);
  EXPECT_EQ(render::blank_frame_reason(first), "");
  EXPECT_NE(first.pixels, second.pixels);  // the crowd moved
  // The plots go beside the frames' folder: here the run directory.
  for (const char* plot : {"density_map.png", "evacuation_curve.png", "exit_flow.png"})
    EXPECT_TRUE(std::filesystem::exists(run / plot)) << plot;
}

TEST(Render, EveryCameraAndColourModeDraws) {
  const std::filesystem::path run = finished_run();
  const std::vector<std::vector<std::string>> views = {
      {"--camera", "perspective", "--color", "density"},
      {"--camera", "follow", "--agent", "3", "--color", "group"},
      {"--camera", "top", "--box", "0,0;20,20", "--color", "stuck", "--overlay", "cells", "--overlay", "portals",
       "--overlay", "paths"},
      {"--color", "exit", "--supersample", "1"}};
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::filesystem::path out = run / ("view" + std::to_string(i));
    std::vector<std::string> args = {"-q", "render", run.string(), "-o", out.string(), "--size", "256x144",
                                     "--every", "8", "--no-plots", "--cache", cache_dir()};
    args.insert(args.end(), views[i].begin(), views[i].end());
    const RunResult r = throng(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const render::Image image = render::read_png(out / "frame_000001.png");
    EXPECT_EQ(render::blank_frame_reason(image), "") << "view " << i;
  }
}

TEST(Render, VideoThroughFfmpeg) {
  const std::filesystem::path run = finished_run();
  const std::filesystem::path video = run / "run.mp4";
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) GTEST_SKIP() << "ffmpeg is not installed";
  const RunResult r = throng({"-q", "render", run.string(), "--no-frames", "--video", video.string(), "--size",
                              "321x181", "--every", "4", "--cache", cache_dir(), "--no-plots"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(video));
  EXPECT_GT(std::filesystem::file_size(video), 1000u);
  // Without ffmpeg: one clear error before any drawing.
  setenv("THRONG_FFMPEG", "no-such-ffmpeg-program", 1);
  const RunResult missing = throng({"-q", "render", run.string(), "--no-frames", "--video", (run / "x.mp4").string(),
                                    "--cache", cache_dir()});
  unsetenv("THRONG_FFMPEG");
  expect_one_error(missing, 1, "ffmpeg");
}

TEST(Render, RunWithFramesRendersWhileSimulating) {
  const std::filesystem::path dir = work_dir() / "live";
  const RunResult r = throng({"-q", "run", kEvacuation, "-o", dir.string(), "--cache", cache_dir(), "--agents", "20",
                              "--max-steps", "40", "--every", "10", "--frames", "--size", "200x120"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count_frames(dir / "frames"), 5u);  // steps 0, 10, 20, 30, 40
  EXPECT_EQ(render::blank_frame_reason(render::read_png(dir / "frames" / "frame_000004.png")), "");
  EXPECT_TRUE(std::filesystem::exists(dir / "evacuation_curve.png"));
}

TEST(Render, BadInputIsOneErrorLine) {
  const std::filesystem::path run = finished_run();
  const std::string c = cache_dir();
  expect_one_error(throng({"render", (work_dir() / "nowhere").string()}), 1, "no such run directory");
  const std::filesystem::path bare = work_dir() / "bare";
  ASSERT_EQ(throng({"-q", "run", kEvacuation, "-o", bare.string(), "--cache", c, "--agents", "5", "--max-steps", "5",
                    "--no-trajectories"})
                .exit_code,
            0);
  expect_one_error(throng({"render", bare.string(), "--cache", c}), 1, "trajectories.bin");
  expect_one_error(throng({"render", run.string(), "--size", "0x0"}), 2, "--size");
  expect_one_error(throng({"render", run.string(), "--size", "100000x100000"}), 2, "--size");
  expect_one_error(throng({"render", run.string(), "--size", "wide"}), 2, "--size");
  expect_one_error(throng({"render", run.string(), "--color", "rainbow"}), 2, "--color");
  expect_one_error(throng({"render", run.string(), "--camera", "drone"}), 2, "--camera");
  std::ofstream(work_dir() / "a-file") << "not a directory\n";
  expect_one_error(throng({"render", run.string(), "-o", (work_dir() / "a-file" / "frames").string(), "--cache", c}), 1,
                   "frames");
}

}  // namespace
}  // namespace throng::test
