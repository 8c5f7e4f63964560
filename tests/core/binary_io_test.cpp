#include "throng/core/binary_io.hpp"
#include "throng/core/error.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>

// The largest single allocation since the last reset: shows that a huge
// count is refused before anything is allocated for it. Not inlined, so
// that the compiler sees new and delete paired rather than malloc and free.
namespace {
std::atomic<std::size_t> largest_allocation{0};
}  // namespace

[[gnu::noinline]] void* operator new(std::size_t n) {
  std::size_t seen = largest_allocation.load(std::memory_order_relaxed);
  while (n > seen && !largest_allocation.compare_exchange_weak(seen, n, std::memory_order_relaxed)) {
  }
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace throng {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMiB = std::size_t{1} << 20;
const fs::path kFile = "records.bin";  // only named in errors

// A fresh, empty folder for one test.
fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("throng_binary_io_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string error_of(const auto& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// One of everything the writer and reader know, in a fixed order.
std::string sample_record() {
  BinaryWriter w;
  w.u8(0xab);
  w.u32(0xdeadbeef);
  w.i32(-7);
  w.u64(0x0123456789abcdefULL);
  w.f32(-1.5F);
  w.f64(3.25);
  w.put(std::int16_t{-2});
  w.string("naïve");
  w.string<std::uint32_t>("");
  w.string<std::uint32_t>("exit A");
  w.array(std::vector<std::uint64_t>{1, 2, 3});
  w.list(std::vector<double>{0.5, -0.0}, [&](double d) { w.f64(d); });
  w.zeros(3);
  w.bytes("END");
  return w.buffer();
}

// Reads sample_record() back, checking every value.
void read_sample(BinaryReader& r) {
  EXPECT_EQ(r.u8(), 0xab);
  EXPECT_EQ(r.u32(), 0xdeadbeef);
  EXPECT_EQ(r.i32(), -7);
  EXPECT_EQ(r.u64(), 0x0123456789abcdefULL);
  EXPECT_EQ(r.f32(), -1.5F);
  EXPECT_EQ(r.f64(), 3.25);
  EXPECT_EQ(r.get<std::int16_t>(), -2);
  EXPECT_EQ(r.string(), "naïve");
  EXPECT_EQ(r.string<std::uint32_t>(), "");
  EXPECT_EQ(r.string<std::uint32_t>(), "exit A");
  EXPECT_EQ(r.array<std::uint64_t>(3), (std::vector<std::uint64_t>{1, 2, 3}));
  const std::vector<double> list = r.list<double>(8, [&] { return r.f64(); });
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0], 0.5);
  EXPECT_TRUE(std::signbit(list[1]));
  r.skip(3);
  EXPECT_EQ(r.bytes(3), "END");
}

TEST(BinaryIo, RoundTrip) {
  const std::string bytes = sample_record();
  BinaryReader r(bytes, kFile, "corrupt test file", "record");
  read_sample(r);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(r.offset(), bytes.size());
}

TEST(BinaryIo, ExtremeValuesRoundTrip) {
  BinaryWriter w;
  w.u64(std::numeric_limits<std::uint64_t>::max());
  w.i32(std::numeric_limits<std::int32_t>::min());
  w.f64(std::numeric_limits<double>::infinity());
  w.f64(std::numeric_limits<double>::denorm_min());
  w.f32(std::numeric_limits<float>::quiet_NaN());
  BinaryReader r(w.buffer(), kFile, "corrupt test file", "record");
  EXPECT_EQ(r.u64(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(r.i32(), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(r.f64(), std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.f64(), std::numeric_limits<double>::denorm_min());
  EXPECT_TRUE(std::isnan(r.f32()));
  EXPECT_TRUE(r.at_end());
}

TEST(BinaryIo, BytesAreLittleEndian) {
  BinaryWriter w;
  w.u32(0x01020304);
  w.i32(-2);
  w.f64(1.0);
  w.string<std::uint32_t>("ab");
  w.length<std::uint64_t>(5);
  EXPECT_EQ(w.buffer(), std::string("\x04\x03\x02\x01"
                                    "\xfe\xff\xff\xff"
                                    "\x00\x00\x00\x00\x00\x00\xf0\x3f"
                                    "\x02\x00\x00\x00"
                                    "ab"
                                    "\x05\x00\x00\x00\x00\x00\x00\x00",
                                    30));
  std::ostringstream out;
  w.write_to(out);
  EXPECT_EQ(out.str(), w.buffer());
  w.clear();
  EXPECT_EQ(w.size(), 0u);
}

TEST(BinaryIo, TruncationAtEveryByteIsAClearError) {
  const std::string bytes = sample_record();
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    BinaryReader r(std::string_view(bytes).substr(0, cut), kFile, "corrupt test file", "record");
    const std::string error = error_of([&] { read_sample(r); });
    EXPECT_NE(error.find("records.bin: corrupt test file: the record is truncated"), std::string::npos)
        << "cut at " << cut << ": " << error;
  }
}

TEST(BinaryIo, ReadsPastTheEndSayWhatWasExpected) {
  const std::string bytes("\x01\x02", 2);
  BinaryReader r(bytes, kFile, "corrupt test file", "footer");
  const std::string error = error_of([&] { r.u32(); });
  EXPECT_NE(error.find("the footer is truncated (4 bytes expected at byte 0, 2 left)"), std::string::npos) << error;
  EXPECT_EQ(r.offset(), 0u);  // a failed read moves nothing
  EXPECT_FALSE(error_of([&] { r.skip(3); }).empty());
  EXPECT_FALSE(error_of([&] { r.bytes(3); }).empty());
  r.skip(2);
  EXPECT_TRUE(r.at_end());
  EXPECT_FALSE(error_of([&] { r.u8(); }).empty());
}

TEST(BinaryIo, HugeCountIsRefusedWithoutAllocating) {
  largest_allocation = 0;
  EXPECT_EQ(std::vector<char>(2 * kMiB).size(), 2 * kMiB);
  ASSERT_GE(largest_allocation.load(), 2 * kMiB);  // the measure works

  // 2^31 items: a few GiB if it were allocated, small enough to be allocatable.
  BinaryWriter w;
  w.u64(std::uint64_t{1} << 31);
  w.zeros(64);
  const std::string bytes = w.buffer();
  const auto expect_refused = [&](const auto& read) {
    BinaryReader r(bytes, kFile, "corrupt test file", "record");
    largest_allocation = 0;
    const std::string error = error_of([&] { read(r); });
    EXPECT_LT(largest_allocation.load(), kMiB);
    EXPECT_NE(error.find("record is truncated or corrupt (a count of 2147483648 items"), std::string::npos) << error;
  };
  expect_refused([](BinaryReader& r) { r.string(); });
  expect_refused([](BinaryReader& r) { r.count(1); });
  expect_refused([](BinaryReader& r) { r.count(0); });  // taken as 1 byte each
  expect_refused([](BinaryReader& r) { r.list<double>(8, [&] { return r.f64(); }); });
  expect_refused([](BinaryReader& r) { r.array<double>(r.u64()); });

  // Each item's least size counts: 9 items of 8 bytes do not fit in 64.
  BinaryWriter nine;
  nine.u32(9);
  nine.zeros(64);
  BinaryReader r(nine.buffer(), kFile, "corrupt test file", "record");
  EXPECT_FALSE(error_of([&] { r.count<std::uint32_t>(8); }).empty());
  BinaryReader fits(nine.buffer(), kFile, "corrupt test file", "record");
  EXPECT_EQ(fits.count<std::uint32_t>(7), 9u);
}

TEST(BinaryIo, FailNamesTheFileAndContext) {
  BinaryReader r("", kFile, "corrupted .navmesh file", "payload");
  EXPECT_EQ(error_of([&] { r.fail("a cell has a broken loop"); }),
            "records.bin: corrupted .navmesh file: a cell has a broken loop");
}

TEST(BinaryIo, LengthsTooLongForTheirPrefixAreRefused) {
  BinaryWriter w;
  EXPECT_THROW(w.length<std::uint8_t>(256), std::length_error);
  EXPECT_THROW(w.string<std::uint8_t>(std::string(300, 'x')), std::length_error);
  EXPECT_EQ(w.size(), 0u);
  w.length<std::uint8_t>(255);
  EXPECT_EQ(w.buffer(), "\xff");
}

// ---- read_file_bytes ---------------------------------------------------------

TEST(ReadFileBytes, ReadsARegularFileAndALinkToOne) {
  const fs::path dir = scratch_dir("regular");
  const std::string bytes = sample_record();
  std::ofstream(dir / "f.bin", std::ios::binary) << bytes;
  EXPECT_EQ(read_file_bytes(dir / "f.bin", bytes.size()), bytes);
  fs::create_symlink(dir / "f.bin", dir / "link.bin");
  EXPECT_EQ(read_file_bytes(dir / "link.bin", kMiB), bytes);
  std::ofstream(dir / "empty.bin", std::ios::binary);
  EXPECT_EQ(read_file_bytes(dir / "empty.bin", 0), "");
}

TEST(ReadFileBytes, RefusesFilesOverTheLimit) {
  const fs::path dir = scratch_dir("limit");
  std::ofstream(dir / "f.bin", std::ios::binary) << "0123456789";
  const std::string error = error_of([&] { read_file_bytes(dir / "f.bin", 9); });
  EXPECT_NE(error.find("f.bin: is 10 bytes long, more than the 9 accepted"), std::string::npos) << error;
}

TEST(ReadFileBytes, RefusesMissingFilesAndDirectories) {
  const fs::path dir = scratch_dir("missing");
  EXPECT_NE(error_of([&] { read_file_bytes(dir / "nope.bin", kMiB); }).find("nope.bin: no such file"),
            std::string::npos);
  fs::create_symlink(dir / "nope.bin", dir / "dangling.bin");
  EXPECT_NE(error_of([&] { read_file_bytes(dir / "dangling.bin", kMiB); }).find("no such file"), std::string::npos);
  EXPECT_NE(error_of([&] { read_file_bytes(dir, kMiB); }).find("is a directory"), std::string::npos);
}

// A device has no end: reading one "up to the limit" would still hang on
// some, and a pipe can block on open. All are refused before opening.
TEST(ReadFileBytes, RefusesDevicesPipesAndLinksToThem) {
  const fs::path dir = scratch_dir("devices");
  for (const fs::path device : {"/dev/zero", "/dev/urandom", "/dev/null"})
    EXPECT_NE(error_of([&] { read_file_bytes(device, kMiB); }).find("is not a regular file"), std::string::npos)
        << device;
  fs::create_symlink("/dev/zero", dir / "zero.navmesh");
  fs::create_symlink("/dev/urandom", dir / "random.navmesh");
  EXPECT_NE(error_of([&] { read_file_bytes(dir / "zero.navmesh", kMiB); }).find("is not a regular file"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_file_bytes(dir / "random.navmesh", kMiB); }).find("is not a regular file"),
            std::string::npos);
  ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0);
  EXPECT_NE(error_of([&] { read_file_bytes(dir / "pipe", kMiB); }).find("is not a regular file"), std::string::npos);
}

}  // namespace
}  // namespace throng
