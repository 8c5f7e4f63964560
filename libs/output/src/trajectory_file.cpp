// trajectories.bin, format version 1 (docs/trajectory-format.md has the
// byte-by-byte tables). Everything is little-endian:
//   header   "THRGTRAJ" | u32 version | u32 sample bytes | u64 seed | f64 dt | u32 every
//            | u32 scene name bytes | f64 xmin, ymin, xmax, ymax | scene name
//   frames   per frame: u64 frame | u64 step | f64 time | u32 agent count, then the samples
//            (u32 id | f32 x, y, z, vx, vy)
//   footer   u32 agent count | agents (40 bytes each) | u32 exit count | exits (u32 length + bytes)
//   index    u64 byte offset of each frame
//   trailer  u64 footer offset | u64 index offset | u64 frame count | "THRGTRAJ"
// The trailer sits at a fixed distance from the end so that a reader finds
// the footer and the index without scanning the frames, and a file whose
// writer stopped early (no trailer) is recognised as truncated.
#include "throng/output/trajectory_file.hpp"

#include "throng/core/binary_io.hpp"
#include "throng/core/error.hpp"

#include <limits>
#include <mutex>
#include <stdexcept>
#include <string_view>

namespace throng::output {

namespace {

constexpr std::string_view kMagic = "THRGTRAJ";
constexpr std::uint32_t kFormatVersion = 1;

constexpr std::size_t kFixedHeaderBytes = 8 + 4 + 4 + 8 + 8 + 4 + 4 + 4 * 8;
constexpr std::size_t kFrameRecordBytes = 8 + 8 + 8 + 4;
constexpr std::size_t kSampleBytes = 4 + 5 * 4;
constexpr std::size_t kAgentBytes = 4 + 4 + 4 + 4 + 8 + 8 + 4 + 1 + 3;
constexpr std::size_t kIndexEntryBytes = 8;
constexpr std::size_t kTrailerBytes = 8 + 8 + 8 + 8;

// How every reading error starts; the reader adds which part is wrong.
constexpr std::string_view kCorrupt = "corrupt trajectory file";

// ---- encoding --------------------------------------------------------------

void encode_header(BinaryWriter& out, const TrajectoryHeader& h, const std::filesystem::path& path) {
  out.bytes(kMagic);
  out.put(kFormatVersion);
  out.put(static_cast<std::uint32_t>(kSampleBytes));
  out.put(h.seed);
  out.put(h.dt);
  out.put(h.every);
  if (h.scene.size() > std::numeric_limits<std::uint32_t>::max()) throw InputError(path, "the scene name is too long");
  out.length<std::uint32_t>(h.scene.size());
  out.put(h.bounds.min.x());
  out.put(h.bounds.min.y());
  out.put(h.bounds.max.x());
  out.put(h.bounds.max.y());
  out.bytes(h.scene);
}

void encode_frame(BinaryWriter& out, const TrajectoryFrame& f, const std::filesystem::path& path) {
  if (f.agents.size() > std::numeric_limits<std::uint32_t>::max())
    throw InputError(path, "a frame has more than 2^32 agents");
  out.put(f.frame);
  out.put(f.step);
  out.put(f.time_s);
  out.length<std::uint32_t>(f.agents.size());
  for (const TrajectorySample& s : f.agents) {
    out.put(s.id);
    out.put(s.x), out.put(s.y), out.put(s.z);
    out.put(s.vx), out.put(s.vy);
  }
}

void encode_footer(BinaryWriter& out, const TrajectoryFooter& footer, const std::filesystem::path& path) {
  if (footer.agents.size() > std::numeric_limits<std::uint32_t>::max() ||
      footer.exit_names.size() > std::numeric_limits<std::uint32_t>::max())
    throw InputError(path, "the agent table or the exit list has more than 2^32 entries");
  out.length<std::uint32_t>(footer.agents.size());
  for (const TrajectoryAgent& a : footer.agents) {
    out.put(a.id);
    out.put(a.group);
    out.put(a.radius);
    out.put(a.preferred_speed);
    out.put(a.spawn_step);
    out.put(a.end_step);
    out.put(a.exit);
    out.put(static_cast<std::uint8_t>(a.fate));
    out.zeros(3);  // padding: keeps each agent row a multiple of 8 bytes
  }
  out.length<std::uint32_t>(footer.exit_names.size());
  for (const std::string& name : footer.exit_names) {
    if (name.size() > std::numeric_limits<std::uint32_t>::max()) throw InputError(path, "a name is longer than 4 GiB");
    out.string<std::uint32_t>(name);
  }
}

// ---- reading helpers -------------------------------------------------------

struct Trailer {
  std::uint64_t footer_offset = 0;
  std::uint64_t index_offset = 0;
  std::uint64_t frame_count = 0;
};

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& why) { throw InputError(path, why); }

std::string read_range(std::ifstream& in, std::uint64_t offset, std::uint64_t size, const std::filesystem::path& path) {
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.clear();  // a failed read (say, of a file cut while open) must not poison the next ones
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (!in) fail(path, "cannot read " + std::to_string(size) + " bytes at offset " + std::to_string(offset));
  return bytes;
}

void check_magic(std::string_view bytes, const std::filesystem::path& path) {
  if (bytes.substr(0, kMagic.size()) != kMagic) fail(path, "not a trajectory file (bad magic number)");
}

// The fixed part of the header tells the version and how long the rest is.
TrajectoryHeader decode_header(std::ifstream& in, std::uint64_t file_size, const std::filesystem::path& path,
                               std::uint64_t& header_size) {
  if (file_size < kMagic.size()) fail(path, "not a trajectory file (shorter than its magic number)");
  check_magic(read_range(in, 0, kMagic.size(), path), path);
  if (file_size < kFixedHeaderBytes) fail(path, "truncated trajectory file: the header ends early");
  const std::string fixed = read_range(in, 0, kFixedHeaderBytes, path);
  BinaryReader src(fixed, path, std::string(kCorrupt), "header");
  src.skip(kMagic.size());
  const auto version = src.get<std::uint32_t>();
  if (version != kFormatVersion)
    fail(path, "unsupported trajectory file version " + std::to_string(version) + " (this build reads version " +
                   std::to_string(kFormatVersion) + ")");
  if (src.get<std::uint32_t>() != kSampleBytes) src.fail("the sample size is not " + std::to_string(kSampleBytes));
  TrajectoryHeader h;
  h.seed = src.get<std::uint64_t>();
  h.dt = src.get<double>();
  h.every = src.get<std::uint32_t>();
  const auto scene_bytes = src.get<std::uint32_t>();
  h.bounds.min.x() = src.get<double>();
  h.bounds.min.y() = src.get<double>();
  h.bounds.max.x() = src.get<double>();
  h.bounds.max.y() = src.get<double>();
  header_size = kFixedHeaderBytes + scene_bytes;
  if (header_size + kTrailerBytes > file_size) fail(path, "truncated trajectory file: the header ends early");
  h.scene = read_range(in, kFixedHeaderBytes, scene_bytes, path);
  return h;
}

Trailer decode_trailer(std::ifstream& in, std::uint64_t file_size, std::uint64_t header_size,
                       const std::filesystem::path& path) {
  const std::string bytes = read_range(in, file_size - kTrailerBytes, kTrailerBytes, path);
  BinaryReader src(bytes, path, std::string(kCorrupt), "trailer");
  Trailer t;
  t.footer_offset = src.get<std::uint64_t>();
  t.index_offset = src.get<std::uint64_t>();
  t.frame_count = src.get<std::uint64_t>();
  if (src.bytes(kMagic.size()) != kMagic)
    fail(path, "truncated trajectory file: no trailer (the writer did not finish, or the copy is incomplete)");
  // The index fills exactly the space between its offset and the trailer.
  const std::uint64_t index_space = file_size - kTrailerBytes;
  const bool consistent = header_size <= t.footer_offset && t.footer_offset <= t.index_offset &&
                          t.index_offset <= index_space &&
                          (index_space - t.index_offset) / kIndexEntryBytes == t.frame_count &&
                          (index_space - t.index_offset) % kIndexEntryBytes == 0;
  if (!consistent)
    fail(path, "inconsistent trajectory file: the trailer's offsets and frame count (" +
                   std::to_string(t.frame_count) + ") do not match the file size " + std::to_string(file_size));
  return t;
}

TrajectoryFooter decode_footer(std::string_view bytes, const std::filesystem::path& path) {
  BinaryReader src(bytes, path, std::string(kCorrupt), "footer");
  TrajectoryFooter footer;
  footer.agents.resize(src.count<std::uint32_t>(kAgentBytes));
  for (TrajectoryAgent& a : footer.agents) {
    a.id = src.get<std::uint32_t>();
    a.group = src.get<std::uint32_t>();
    a.radius = src.get<float>();
    a.preferred_speed = src.get<float>();
    a.spawn_step = src.get<std::uint64_t>();
    a.end_step = src.get<std::uint64_t>();
    a.exit = src.get<std::int32_t>();
    const auto fate = src.get<std::uint8_t>();
    if (fate > static_cast<std::uint8_t>(AgentFate::stuck)) src.fail("agent " + std::to_string(a.id) + " has no fate");
    a.fate = static_cast<AgentFate>(fate);
    src.skip(3);
  }
  footer.exit_names.resize(src.count<std::uint32_t>(4));
  for (std::string& name : footer.exit_names) name = src.string<std::uint32_t>();
  if (src.remaining() != 0) src.fail("the footer does not end where the index begins");
  return footer;
}

// Frames are stored back to back from the end of the header to the footer;
// frame i ends where frame i + 1 (or, for the last, the footer) begins. Each
// frame's agent count is checked against that extent when it is read.
std::vector<std::uint64_t> decode_index(std::string_view bytes, const Trailer& t, std::uint64_t header_size,
                                        const std::filesystem::path& path) {
  BinaryReader src(bytes, path, std::string(kCorrupt), "frame index");
  const std::vector<std::uint64_t> offsets = src.array<std::uint64_t>(t.frame_count);
  std::uint64_t earliest = header_size;  // where the next frame may start at the soonest
  for (const std::uint64_t& offset : offsets) {
    if (&offset == &offsets.front() && offset != header_size) src.fail("the first frame does not follow the header");
    if (offset < earliest) src.fail("two frames of the index overlap");
    if (offset > t.footer_offset || t.footer_offset - offset < kFrameRecordBytes)
      src.fail("a frame runs into the footer");
    earliest = offset + kFrameRecordBytes;
  }
  if (offsets.empty() && t.footer_offset != header_size) src.fail("no frames, yet bytes between header and footer");
  return offsets;
}

std::uint64_t file_size_of(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "no such trajectory file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) fail(path, "cannot read the trajectory file's size: " + ec.message());
  return size;
}

}  // namespace

// ---- writer ------------------------------------------------------------------

struct TrajectoryWriter::Impl {
  std::filesystem::path path;
  // Declared before `out` so that it outlives the stream, which flushes into it when destroyed.
  std::vector<char> stream_buffer = std::vector<char>(std::size_t{1} << 20);
  std::ofstream out;
  BinaryWriter scratch;                // one frame's bytes at a time, reused
  std::vector<std::uint64_t> offsets;  // where each frame starts: all the writer keeps per frame
  std::uint64_t position = 0;          // bytes written so far
  bool finished = false;

  void append(const BinaryWriter& bytes) {
    bytes.write_to(out);
    if (!out) throw InputError(path, "cannot write the trajectory file (disk full?)");
    position += bytes.size();
  }
  void require_open(const char* what) const {
    if (finished) throw std::logic_error(std::string("TrajectoryWriter::") + what + " after finish()");
  }
};

TrajectoryWriter::TrajectoryWriter(const std::filesystem::path& path, const TrajectoryHeader& header)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  // Small frames would otherwise each cost a system call once the default 8 KiB buffer fills.
  impl_->out.rdbuf()->pubsetbuf(impl_->stream_buffer.data(), static_cast<std::streamsize>(impl_->stream_buffer.size()));
  impl_->out.open(path, std::ios::binary | std::ios::trunc);
  if (!impl_->out) throw InputError(path, "cannot create the trajectory file");
  encode_header(impl_->scratch, header, path);
  impl_->append(impl_->scratch);
}

// A writer dropped without finish() leaves the frames without a trailer: the
// reader then reports the file as truncated rather than trusting it.
TrajectoryWriter::~TrajectoryWriter() = default;

void TrajectoryWriter::write(const TrajectoryFrame& frame) {
  impl_->require_open("write");
  impl_->scratch.clear();
  encode_frame(impl_->scratch, frame, impl_->path);
  impl_->offsets.push_back(impl_->position);
  impl_->append(impl_->scratch);
}

void TrajectoryWriter::finish(const TrajectoryFooter& footer) {
  impl_->require_open("finish");
  Impl& w = *impl_;
  const std::uint64_t footer_offset = w.position;
  w.scratch.clear();
  encode_footer(w.scratch, footer, w.path);
  w.append(w.scratch);

  const std::uint64_t index_offset = w.position;
  w.scratch.clear();
  w.scratch.array(w.offsets);
  w.scratch.put(footer_offset);
  w.scratch.put(index_offset);
  w.scratch.put(static_cast<std::uint64_t>(w.offsets.size()));
  w.scratch.bytes(kMagic);
  w.append(w.scratch);

  w.out.close();
  if (!w.out) throw InputError(w.path, "cannot finish writing the trajectory file (disk full?)");
  w.finished = true;
}

std::uint64_t TrajectoryWriter::frames_written() const { return impl_->offsets.size(); }

// ---- reader ------------------------------------------------------------------

struct TrajectoryReader::Impl {
  std::filesystem::path path;
  TrajectoryHeader header;
  TrajectoryFooter footer;
  std::vector<std::uint64_t> offsets;
  std::uint64_t footer_offset = 0;
  // frame() is const but moves the read position: one reader at a time.
  mutable std::mutex mutex;
  mutable std::ifstream in;
};

TrajectoryReader::TrajectoryReader(const std::filesystem::path& path) : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.path = path;
  const std::uint64_t size = file_size_of(path);
  r.in.open(path, std::ios::binary);
  if (!r.in) fail(path, "cannot open the trajectory file");
  std::uint64_t header_size = 0;
  r.header = decode_header(r.in, size, path, header_size);
  const Trailer trailer = decode_trailer(r.in, size, header_size, path);
  r.footer_offset = trailer.footer_offset;
  r.footer = decode_footer(read_range(r.in, trailer.footer_offset, trailer.index_offset - trailer.footer_offset, path),
                           path);
  r.offsets = decode_index(read_range(r.in, trailer.index_offset, trailer.frame_count * kIndexEntryBytes, path),
                           trailer, header_size, path);
}

TrajectoryReader::~TrajectoryReader() = default;
TrajectoryReader::TrajectoryReader(TrajectoryReader&&) noexcept = default;
TrajectoryReader& TrajectoryReader::operator=(TrajectoryReader&&) noexcept = default;

const TrajectoryHeader& TrajectoryReader::header() const { return impl_->header; }
const TrajectoryFooter& TrajectoryReader::footer() const { return impl_->footer; }
std::uint64_t TrajectoryReader::frame_count() const { return impl_->offsets.size(); }

TrajectoryFrame TrajectoryReader::frame(std::uint64_t index) const {
  const Impl& r = *impl_;
  if (index >= r.offsets.size())
    throw std::out_of_range(r.path.string() + ": no frame " + std::to_string(index) + " (the file has " +
                            std::to_string(r.offsets.size()) + " frames)");
  const std::uint64_t begin = r.offsets[index];
  const std::uint64_t end = index + 1 < r.offsets.size() ? r.offsets[index + 1] : r.footer_offset;

  const std::lock_guard lock(r.mutex);
  const std::string bytes = read_range(r.in, begin, end - begin, r.path);
  BinaryReader src(bytes, r.path, std::string(kCorrupt), "frame " + std::to_string(index));
  TrajectoryFrame f;
  f.frame = src.get<std::uint64_t>();
  f.step = src.get<std::uint64_t>();
  f.time_s = src.get<double>();
  const auto count = src.get<std::uint32_t>();
  if (src.remaining() != std::uint64_t{count} * kSampleBytes)
    src.fail("frame " + std::to_string(index) + " holds " + std::to_string(src.remaining()) + " bytes for " +
             std::to_string(count) + " agents");
  f.agents.resize(count);
  for (TrajectorySample& s : f.agents) {
    s.id = src.get<std::uint32_t>();
    s.x = src.get<float>(), s.y = src.get<float>(), s.z = src.get<float>();
    s.vx = src.get<float>(), s.vy = src.get<float>();
  }
  return f;
}

}  // namespace throng::output
