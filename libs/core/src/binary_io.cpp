#include "throng/core/binary_io.hpp"

#include "throng/core/error.hpp"

#include <fstream>
#include <ostream>
#include <stdexcept>

namespace throng {

namespace binary_detail {

void throw_length_overflow(std::uint64_t length, std::size_t prefix_bytes) {
  throw std::length_error("BinaryWriter: a length of " + std::to_string(length) + " does not fit in " +
                          std::to_string(prefix_bytes) + " bytes");
}

}  // namespace binary_detail

void BinaryWriter::write_to(std::ostream& out) const {
  out.write(bytes_.data(), static_cast<std::streamsize>(bytes_.size()));
}

BinaryReader::BinaryReader(std::string_view bytes, std::filesystem::path file, std::string context, std::string part)
    : bytes_(bytes), file_(std::move(file)), context_(std::move(context)), part_(std::move(part)) {}

std::string_view BinaryReader::bytes(std::size_t n) {
  need(n);
  const std::string_view s = bytes_.substr(at_, n);
  at_ += n;
  return s;
}

void BinaryReader::skip(std::size_t n) {
  need(n);
  at_ += n;
}

void BinaryReader::fail(std::string_view why) const { throw InputError(file_, context_ + ": " + std::string(why)); }

void BinaryReader::truncated(std::size_t n) const {
  fail("the " + part_ + " is truncated (" + std::to_string(n) + " bytes expected at byte " + std::to_string(at_) +
       ", " + std::to_string(remaining()) + " left)");
}

// A count too large for what is left is a cut file as often as a corrupt
// one: the message says both.
void BinaryReader::count_too_large(std::uint64_t n, std::size_t min_item_bytes) const {
  fail("the " + part_ + " is truncated or corrupt (a count of " + std::to_string(n) + " items of " +
       std::to_string(min_item_bytes) + " bytes or more at byte " + std::to_string(at_) + ", " +
       std::to_string(remaining()) + " bytes left)");
}

namespace {

// Only a regular file has a size known in advance: a device or a pipe can
// be read forever, and opening a pipe can block.
void check_regular_file(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);  // follows symbolic links
  if (status.type() == std::filesystem::file_type::not_found) throw InputError(path, "no such file");
  if (ec) throw InputError(path, "cannot read file: " + ec.message());
  if (std::filesystem::is_directory(status)) throw InputError(path, "is a directory, not a file");
  if (!std::filesystem::is_regular_file(status))
    throw InputError(path, "is not a regular file (a device, a pipe or a socket?), refusing to read it");
}

}  // namespace

std::string read_file_bytes(const std::filesystem::path& path, std::uint64_t max_bytes) {
  check_regular_file(path);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, "cannot read the file's size: " + ec.message());
  if (size > max_bytes)
    throw InputError(
        path, "is " + std::to_string(size) + " bytes long, more than the " + std::to_string(max_bytes) + " accepted");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "cannot open file for reading");
  // Read no more than the size found above, so that a file replaced or
  // growing meanwhile cannot make the read go on.
  std::string bytes(static_cast<std::size_t>(size), '\0');
  f.read(bytes.data(), static_cast<std::streamsize>(size));
  if (f.bad()) throw InputError(path, "cannot read file");
  if (static_cast<std::uintmax_t>(f.gcount()) != size || f.peek() != std::char_traits<char>::eof())
    throw InputError(path, "the file changed while it was being read");
  return bytes;
}

}  // namespace throng
