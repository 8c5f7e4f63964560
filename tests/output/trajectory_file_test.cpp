// trajectories.bin: what is written is read back bit for bit, frames can be
// read in any order, and every kind of damaged file is an InputError that
// names the file.
#include "throng/output/trajectory_file.hpp"

#include "throng/core/error.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace throng::output {
namespace {

namespace fs = std::filesystem;

// Each test writes into a fresh directory of its own.
class TrajectoryFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("throng-traj-" + std::to_string(::getpid()) + "-" + info->test_suite_name() + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path path(const std::string& name) const { return dir_ / name; }

 private:
  fs::path dir_;
};

TrajectoryHeader sample_header() {
  TrajectoryHeader h;
  h.scene = "plaza at noon";
  h.seed = 0x0123456789abcdefULL;
  h.dt = 0.05;
  h.every = 2;
  h.bounds.add(Vec2(-10.5, -5.25));
  h.bounds.add(Vec2(612.75, 80.125));
  return h;
}

// Frames of up to 40 agents with increasing, gapped ids and arbitrary floats.
std::vector<TrajectoryFrame> random_frames(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::uint32_t> agents(0, 40), gap(1, 5);
  std::uniform_real_distribution<float> position(-500.0f, 500.0f), velocity(-2.0f, 2.0f);
  std::vector<TrajectoryFrame> frames(count);
  for (std::size_t i = 0; i < count; ++i) {
    TrajectoryFrame& f = frames[i];
    f.frame = i;
    f.step = 2 * i;
    f.time_s = 0.05 * static_cast<double>(f.step);
    std::uint32_t id = 0;
    for (std::uint32_t k = agents(rng); k > 0; --k) {
      id += gap(rng);
      f.agents.push_back({id, position(rng), position(rng), position(rng) / 100, velocity(rng), velocity(rng)});
    }
  }
  return frames;
}

TrajectoryFooter sample_footer() {
  TrajectoryFooter footer;
  footer.agents = {
      {1, 0, 0.25f, 1.34f, 0, 812, 1, AgentFate::exited},
      {2, 3, 0.2f, 1.1f, 17, 4000, -1, AgentFate::stuck},
      {5, 1, 0.3f, 0.9f, 120, 9999, -1, AgentFate::remaining},
  };
  footer.exit_names = {"north gate", "süd", ""};
  return footer;
}

void write_file(const fs::path& path, const std::vector<TrajectoryFrame>& frames,
                const TrajectoryFooter& footer = sample_footer(), const TrajectoryHeader& header = sample_header()) {
  TrajectoryWriter writer(path, header);
  for (const TrajectoryFrame& f : frames) writer.write(f);
  writer.finish(footer);
}

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <typename T>
void patch(std::string& bytes, std::size_t at, T value) {
  std::memcpy(bytes.data() + at, &value, sizeof(T));
}

// The reader's error for `path`, which must be an InputError naming the file.
std::string open_error(const fs::path& path) {
  try {
    TrajectoryReader reader(path);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    return e.message();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return {};
}

void expect_same_frame(const TrajectoryFrame& read, const TrajectoryFrame& written) {
  EXPECT_EQ(read.frame, written.frame);
  EXPECT_EQ(read.step, written.step);
  EXPECT_EQ(read.time_s, written.time_s);
  ASSERT_EQ(read.agents.size(), written.agents.size()) << "frame " << written.frame;
  for (std::size_t k = 0; k < written.agents.size(); ++k) {
    const TrajectorySample &r = read.agents[k], &w = written.agents[k];
    EXPECT_EQ(r.id, w.id);
    EXPECT_EQ(r.x, w.x);
    EXPECT_EQ(r.y, w.y);
    EXPECT_EQ(r.z, w.z);
    EXPECT_EQ(r.vx, w.vx);
    EXPECT_EQ(r.vy, w.vy);
  }
}

TEST_F(TrajectoryFile, RoundTripKeepsEveryField) {
  const std::vector<TrajectoryFrame> frames = random_frames(60, 20240611);
  write_file(path("t.bin"), frames);

  const TrajectoryReader reader(path("t.bin"));
  const TrajectoryHeader& h = reader.header();
  const TrajectoryHeader expected = sample_header();
  EXPECT_EQ(h.scene, expected.scene);
  EXPECT_EQ(h.seed, expected.seed);
  EXPECT_EQ(h.dt, expected.dt);
  EXPECT_EQ(h.every, expected.every);
  EXPECT_EQ(h.bounds.min, expected.bounds.min);
  EXPECT_EQ(h.bounds.max, expected.bounds.max);

  const TrajectoryFooter& footer = reader.footer();
  const TrajectoryFooter written = sample_footer();
  ASSERT_EQ(footer.agents.size(), written.agents.size());
  for (std::size_t i = 0; i < written.agents.size(); ++i) {
    const TrajectoryAgent &r = footer.agents[i], &w = written.agents[i];
    EXPECT_EQ(r.id, w.id);
    EXPECT_EQ(r.group, w.group);
    EXPECT_EQ(r.radius, w.radius);
    EXPECT_EQ(r.preferred_speed, w.preferred_speed);
    EXPECT_EQ(r.spawn_step, w.spawn_step);
    EXPECT_EQ(r.end_step, w.end_step);
    EXPECT_EQ(r.exit, w.exit);
    EXPECT_EQ(r.fate, w.fate);
  }
  EXPECT_EQ(footer.exit_names, written.exit_names);

  ASSERT_EQ(reader.frame_count(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) expect_same_frame(reader.frame(i), frames[i]);
}

TEST_F(TrajectoryFile, ReadsFramesInAnyOrder) {
  const std::vector<TrajectoryFrame> frames = random_frames(25, 7);
  write_file(path("t.bin"), frames);
  const TrajectoryReader reader(path("t.bin"));
  for (std::uint64_t i : {17u, 3u, 24u, 0u, 17u, 11u}) expect_same_frame(reader.frame(i), frames[i]);
  EXPECT_THROW(reader.frame(25), std::out_of_range);
}

TEST_F(TrajectoryFile, ReaderCanBeMoved) {
  const std::vector<TrajectoryFrame> frames = random_frames(4, 99);
  write_file(path("t.bin"), frames);
  TrajectoryReader first(path("t.bin"));
  TrajectoryReader moved(std::move(first));
  expect_same_frame(moved.frame(2), frames[2]);
  EXPECT_EQ(moved.header().scene, "plaza at noon");
}

TEST_F(TrajectoryFile, EmptyRunHasNoFrames) {
  write_file(path("t.bin"), {}, TrajectoryFooter{});
  const TrajectoryReader reader(path("t.bin"));
  EXPECT_EQ(reader.frame_count(), 0u);
  EXPECT_TRUE(reader.footer().agents.empty());
  EXPECT_TRUE(reader.footer().exit_names.empty());
  EXPECT_EQ(reader.header().scene, "plaza at noon");
  EXPECT_THROW(reader.frame(0), std::out_of_range);
}

TEST_F(TrajectoryFile, WriterCountsFrames) {
  TrajectoryWriter writer(path("t.bin"), sample_header());
  EXPECT_EQ(writer.frames_written(), 0u);
  for (const TrajectoryFrame& f : random_frames(3, 1)) writer.write(f);
  EXPECT_EQ(writer.frames_written(), 3u);
  writer.finish({});
  EXPECT_EQ(TrajectoryReader(path("t.bin")).frame_count(), 3u);
}

TEST_F(TrajectoryFile, UnfinishedWriterLeavesATruncatedFile) {
  {
    TrajectoryWriter writer(path("t.bin"), sample_header());
    for (const TrajectoryFrame& f : random_frames(5, 3)) writer.write(f);
  }  // destroyed without finish()
  EXPECT_NE(open_error(path("t.bin")).find("truncated"), std::string::npos);
}

TEST_F(TrajectoryFile, BadMagicIsAnInputError) {
  write_file(path("t.bin"), random_frames(2, 5));
  std::string bytes = bytes_of(path("t.bin"));
  bytes[0] = 'X';
  put_bytes(path("bad.bin"), bytes);
  EXPECT_NE(open_error(path("bad.bin")).find("bad magic"), std::string::npos);

  put_bytes(path("text.bin"), "frame,time,id,x,y,z,vx,vy\n");
  EXPECT_NE(open_error(path("text.bin")).find("magic"), std::string::npos);
}

TEST_F(TrajectoryFile, MissingFileIsAnInputError) {
  EXPECT_NE(open_error(path("nowhere.bin")).find("no such"), std::string::npos);
  fs::create_directories(path("a-directory"));
  EXPECT_NE(open_error(path("a-directory")).find("no such"), std::string::npos);
}

TEST_F(TrajectoryFile, UnsupportedVersionIsAnInputError) {
  write_file(path("t.bin"), random_frames(2, 5));
  std::string bytes = bytes_of(path("t.bin"));
  patch<std::uint32_t>(bytes, 8, 2);
  put_bytes(path("v2.bin"), bytes);
  EXPECT_NE(open_error(path("v2.bin")).find("version 2"), std::string::npos);
}

TEST_F(TrajectoryFile, TruncatedCopyIsAnInputError) {
  write_file(path("t.bin"), random_frames(8, 11));
  const std::string bytes = bytes_of(path("t.bin"));
  for (std::size_t keep : {bytes.size() - 1, bytes.size() - 8, bytes.size() - 32, bytes.size() / 2, std::size_t{80},
                           std::size_t{20}, std::size_t{0}}) {
    put_bytes(path("cut.bin"), bytes.substr(0, keep));
    EXPECT_FALSE(open_error(path("cut.bin")).empty()) << "kept " << keep << " of " << bytes.size() << " bytes";
  }
}

TEST_F(TrajectoryFile, FrameCountInconsistentWithSizeIsAnInputError) {
  write_file(path("t.bin"), random_frames(6, 13));
  std::string bytes = bytes_of(path("t.bin"));
  const std::size_t frame_count_at = bytes.size() - 16;  // trailer: footer, index, frame count, magic
  std::uint64_t count = 0;
  std::memcpy(&count, bytes.data() + frame_count_at, 8);
  ASSERT_EQ(count, 6u);
  patch<std::uint64_t>(bytes, frame_count_at, 7);
  put_bytes(path("bad.bin"), bytes);
  EXPECT_NE(open_error(path("bad.bin")).find("inconsistent"), std::string::npos);
}

TEST_F(TrajectoryFile, AgentCountInconsistentWithFrameSizeIsAnInputError) {
  const std::vector<TrajectoryFrame> frames = random_frames(3, 17);
  write_file(path("t.bin"), frames);
  std::string bytes = bytes_of(path("t.bin"));
  // The first frame follows the 72-byte fixed header and the scene name; its
  // agent count follows frame, step and time.
  const std::size_t count_at = 72 + sample_header().scene.size() + 24;
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + count_at, 4);
  ASSERT_EQ(count, frames[0].agents.size());
  patch<std::uint32_t>(bytes, count_at, count + 1);
  put_bytes(path("bad.bin"), bytes);
  const TrajectoryReader reader(path("bad.bin"));  // frames are checked when read
  expect_same_frame(reader.frame(1), frames[1]);
  EXPECT_THROW(reader.frame(0), InputError);
}

TEST_F(TrajectoryFile, FileSizeIsTheDocumentedFormula) {
  const std::vector<TrajectoryFrame> frames = random_frames(30, 23);
  const TrajectoryFooter footer = sample_footer();
  write_file(path("t.bin"), frames, footer);

  // docs/trajectory-format.md, "File size".
  std::uintmax_t expected = 72 + sample_header().scene.size();
  for (const TrajectoryFrame& f : frames) expected += 28 + 24 * f.agents.size();
  expected += 4 + 40 * footer.agents.size() + 4;
  for (const std::string& name : footer.exit_names) expected += 4 + name.size();
  expected += 8 * frames.size() + 32;
  EXPECT_EQ(fs::file_size(path("t.bin")), expected);
}

TEST_F(TrajectoryFile, UncreatableFileIsAnInputError) {
  put_bytes(path("plain-file"), "x");
  EXPECT_THROW(TrajectoryWriter(path("plain-file") / "t.bin", sample_header()), InputError);
}

}  // namespace
}  // namespace throng::output
