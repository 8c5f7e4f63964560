#include "throng/core/error.hpp"
#include "throng/core/hash.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

namespace throng {
namespace {

std::uint64_t fnv(const char* s) {
  Hasher h;
  h.add(s, std::strlen(s));
  return h.value();
}

TEST(Hasher, MatchesPublishedFnv1aVectors) {
  EXPECT_EQ(fnv(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv("foobar"), 0x85944171f73967e8ULL);
}

TEST(Hasher, IncrementalEqualsOneShot) {
  Hasher h;
  h.add("foo", 3);
  h.add("bar", 3);
  EXPECT_EQ(h.value(), fnv("foobar"));
}

TEST(HashFile, HashesContentAndRejectsMissingFiles) {
  const auto path = std::filesystem::temp_directory_path() / "throng_hash_test.txt";
  std::ofstream(path) << "foobar";
  EXPECT_EQ(hash_file(path), fnv("foobar"));
  std::filesystem::remove(path);
  EXPECT_THROW(hash_file(path), InputError);
}

TEST(ToHex, SixteenLowercaseDigits) { EXPECT_EQ(to_hex(0xabcULL), "0000000000000abc"); }

}  // namespace
}  // namespace throng
