// Trajectories as CSV, one row per agent and frame. Numbers are formatted
// with std::to_chars, which ignores the locale, so the same run gives the
// same bytes on every machine.
#include "throng/core/error.hpp"
#include "throng/output/trajectory_export.hpp"

#include <charconv>
#include <fstream>
#include <string_view>

namespace throng::output {

namespace {

constexpr std::string_view kCsvHeader = "frame,time,id,x,y,z,vx,vy\n";
constexpr int kDecimals = 4;                  // 0.1 mm, 0.1 ms, 0.1 mm/s
constexpr std::size_t kFlushBytes = 1 << 20;  // rows are gathered and written 1 MiB at a time
// The widest double in fixed notation: sign, 309 integer digits, point, decimals.
constexpr std::size_t kWidestFixed = 1 + 309 + 1 + kDecimals;

void append_unsigned(std::string& out, std::uint64_t value) {
  char digits[24];
  const char* end = std::to_chars(digits, digits + sizeof digits, value).ptr;
  out.append(digits, static_cast<std::size_t>(end - digits));
}

// `value` with `kDecimals` digits after the point. A value that rounds to
// zero is written "0.0000", never "-0.0000", so that a row does not depend
// on the sign of a rounding residue.
void append_fixed(std::string& out, double value) {
  char text[kWidestFixed + 8];
  const char* end = std::to_chars(text, text + sizeof text, value, std::chars_format::fixed, kDecimals).ptr;
  std::string_view printed(text, static_cast<std::size_t>(end - text));
  if (printed.starts_with('-') && printed.find_first_not_of("-0.") == std::string_view::npos) printed.remove_prefix(1);
  out.append(printed);
}

void append_row(std::string& out, const TrajectoryFrame& frame, const TrajectorySample& s) {
  append_unsigned(out, frame.frame);
  out += ',';
  append_fixed(out, frame.time_s);
  out += ',';
  append_unsigned(out, s.id);
  for (const float v : {s.x, s.y, s.z, s.vx, s.vy}) {
    out += ',';
    append_fixed(out, v);
  }
  out += '\n';
}

}  // namespace

struct TrajectoryCsvWriter::Impl {
  std::filesystem::path path;
  std::ofstream out;
  std::string pending;  // rows not yet handed to the stream

  void flush_pending() {
    out.write(pending.data(), static_cast<std::streamsize>(pending.size()));
    if (!out) throw InputError(path, "cannot write the CSV trajectory file (disk full?)");
    pending.clear();
  }
};

TrajectoryCsvWriter::TrajectoryCsvWriter(const std::filesystem::path& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->out.open(path, std::ios::binary | std::ios::trunc);
  if (!impl_->out) throw InputError(path, "cannot create the CSV trajectory file");
  impl_->pending.reserve(kFlushBytes + 4096);
  impl_->pending.append(kCsvHeader);
}

// Without finish(), write what was gathered but stay silent about errors:
// a destructor must not throw.
TrajectoryCsvWriter::~TrajectoryCsvWriter() {
  if (!impl_ || !impl_->out.is_open()) return;
  impl_->out.write(impl_->pending.data(), static_cast<std::streamsize>(impl_->pending.size()));
}

void TrajectoryCsvWriter::write(const TrajectoryFrame& frame) {
  for (const TrajectorySample& s : frame.agents) {
    append_row(impl_->pending, frame, s);
    if (impl_->pending.size() >= kFlushBytes) impl_->flush_pending();
  }
}

void TrajectoryCsvWriter::finish() {
  if (!impl_->out.is_open()) return;
  impl_->flush_pending();
  impl_->out.close();
  if (!impl_->out) throw InputError(impl_->path, "cannot finish writing the CSV trajectory file (disk full?)");
}

}  // namespace throng::output
