#pragma once
// Little-endian binary encoding for Throng's own file formats (.navmesh,
// trajectories.bin): a writer that appends values to a byte buffer, a reader
// that checks every read against the bytes left and throws InputError rather
// than reading past the end, and a file read that accepts only a regular
// file of bounded size. The bytes do not depend on the host.

#include <bit>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iosfwd>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace throng {

static_assert(std::numeric_limits<float>::is_iec559 && std::numeric_limits<double>::is_iec559,
              "the binary formats store IEEE-754 floats");

// What the writer and the reader encode: fixed-width integers and floats.
// bool is left out: its size and valid values are not portable.
template <typename T>
concept BinaryScalar = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;

namespace binary_detail {

template <typename T>
void reverse_if_big_endian(char* bytes) {
  if constexpr (std::endian::native == std::endian::big)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
}

template <BinaryScalar T>
void store(char* out, T value) {
  std::memcpy(out, &value, sizeof(T));
  reverse_if_big_endian<T>(out);
}

template <BinaryScalar T>
T load(const char* in) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, in, sizeof(T));
  reverse_if_big_endian<T>(bytes);
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

[[noreturn]] void throw_length_overflow(std::uint64_t length, std::size_t prefix_bytes);

}  // namespace binary_detail

// Appends little-endian values to a byte buffer; write_to() copies the
// buffer to a stream. Lengths written with a narrower prefix than size_t are
// checked and throw std::length_error when they do not fit: callers that can
// meet such input check it first with a message of their own.
class BinaryWriter {
 public:
  template <BinaryScalar T>
  void put(T value) {
    const std::size_t at = grow(sizeof(T));
    binary_detail::store(bytes_.data() + at, value);
  }
  void u8(std::uint8_t v) { put(v); }
  void u32(std::uint32_t v) { put(v); }
  void i32(std::int32_t v) { put(v); }
  void u64(std::uint64_t v) { put(v); }
  void f32(float v) { put(v); }
  void f64(double v) { put(v); }

  // A length or count as a `Len`.
  template <std::unsigned_integral Len = std::uint64_t>
  void length(std::size_t n) {
    if constexpr (sizeof(Len) < sizeof(std::size_t))
      if (n > std::numeric_limits<Len>::max()) binary_detail::throw_length_overflow(n, sizeof(Len));
    put(static_cast<Len>(n));
  }
  // Values back to back, without a length.
  template <BinaryScalar T>
  void array(std::span<const T> values) {
    const std::size_t at = grow(values.size_bytes());  // before data(): growing may move the buffer
    char* out = bytes_.data() + at;
    for (const T v : values) {
      binary_detail::store(out, v);
      out += sizeof(T);
    }
  }
  template <BinaryScalar T>
  void array(const std::vector<T>& values) {
    array(std::span<const T>(values));
  }
  // A `Len` count, then each item as `each(item)` writes it.
  template <std::unsigned_integral Len = std::uint64_t, typename Items, typename F>
  void list(const Items& items, F each) {
    length<Len>(items.size());
    for (const auto& item : items) each(item);
  }
  // A `Len` byte length, then the bytes.
  template <std::unsigned_integral Len = std::uint64_t>
  void string(std::string_view s) {
    length<Len>(s.size());
    bytes(s);
  }
  void bytes(std::string_view s) { bytes_.append(s); }
  void zeros(std::size_t n) { bytes_.append(n, '\0'); }

  const std::string& buffer() const { return bytes_; }
  std::size_t size() const { return bytes_.size(); }
  void clear() { bytes_.clear(); }  // keeps the capacity, for a buffer reused record after record
  // Writes the buffer; the caller checks the stream's state.
  void write_to(std::ostream& out) const;

 private:
  std::size_t grow(std::size_t n) {
    const std::size_t at = bytes_.size();
    bytes_.resize(at + n);
    return at;
  }
  std::string bytes_;
};

// Reads little-endian values from a byte range it does not own. Every read
// is checked against the bytes left, and every count against the bytes its
// items need at the least, before anything is allocated: a corrupt file
// gives an InputError, never a read past the end or a huge allocation.
// Errors name `file` and read "<context>: ..." (context says what is wrong
// with the file as a whole, say "corrupted .navmesh file"); `part` names
// the bytes being read ("payload", "footer").
class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, std::filesystem::path file, std::string context, std::string part);

  template <BinaryScalar T>
  T get() {
    need(sizeof(T));
    const T value = binary_detail::load<T>(bytes_.data() + at_);
    at_ += sizeof(T);
    return value;
  }
  std::uint8_t u8() { return get<std::uint8_t>(); }
  std::uint32_t u32() { return get<std::uint32_t>(); }
  std::int32_t i32() { return get<std::int32_t>(); }
  std::uint64_t u64() { return get<std::uint64_t>(); }
  float f32() { return get<float>(); }
  double f64() { return get<double>(); }

  // A `Len` count of items that take at least `min_item_bytes` each (at
  // least 1 is assumed), refused when the bytes left cannot hold them.
  template <std::unsigned_integral Len = std::uint64_t>
  std::size_t count(std::size_t min_item_bytes) {
    const std::uint64_t n = get<Len>();
    check_count(n, min_item_bytes);
    return static_cast<std::size_t>(n);
  }
  // `n` values back to back.
  template <BinaryScalar T>
  std::vector<T> array(std::uint64_t n) {
    check_count(n, sizeof(T));
    std::vector<T> values(static_cast<std::size_t>(n));
    for (T& v : values) v = get<T>();
    return values;
  }
  // A `Len` count, then each item as `each()` reads it.
  template <typename T, std::unsigned_integral Len = std::uint64_t, typename F>
  std::vector<T> list(std::size_t min_item_bytes, F each) {
    const std::size_t n = count<Len>(min_item_bytes);
    std::vector<T> items;
    items.reserve(n);
    for (std::size_t i = 0; i < n; ++i) items.push_back(each());
    return items;
  }
  // A `Len` byte length, then the bytes.
  template <std::unsigned_integral Len = std::uint64_t>
  std::string string() {
    return std::string(bytes(count<Len>(1)));
  }
  // The next `n` bytes, viewed in the range being read.
  std::string_view bytes(std::size_t n);
  void skip(std::size_t n);

  std::size_t offset() const { return at_; }
  std::size_t remaining() const { return bytes_.size() - at_; }
  bool at_end() const { return at_ == bytes_.size(); }

  // Throws InputError(file, "<context>: why").
  [[noreturn]] void fail(std::string_view why) const;

 private:
  void need(std::size_t n) const {
    if (remaining() < n) truncated(n);
  }
  void check_count(std::uint64_t n, std::size_t min_item_bytes) const {
    if (min_item_bytes == 0) min_item_bytes = 1;
    if (n > remaining() / min_item_bytes) count_too_large(n, min_item_bytes);
  }
  [[noreturn]] void truncated(std::size_t n) const;
  [[noreturn]] void count_too_large(std::uint64_t n, std::size_t min_item_bytes) const;

  std::string_view bytes_;
  std::filesystem::path file_;
  std::string context_;
  std::string part_;
  std::size_t at_ = 0;
};

// The whole of the regular file at `path` (symbolic links followed), at most
// `max_bytes` long. Throws InputError naming the file when it is missing, a
// directory, anything but a regular file (a device such as /dev/zero, a
// pipe: a read from one may never end) or larger than `max_bytes`.
std::string read_file_bytes(const std::filesystem::path& path, std::uint64_t max_bytes);

}  // namespace throng
