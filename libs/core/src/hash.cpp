#include "throng/core/hash.hpp"

#include "throng/core/error.hpp"

#include <cstdio>
#include <fstream>
#include <vector>

namespace throng {

void Hasher::add(std::span<const std::byte> bytes) {
  for (std::byte b : bytes) {
    h_ ^= static_cast<std::uint64_t>(b);
    h_ *= 0x100000001b3ULL;
  }
}

void Hasher::add(const void* data, std::size_t size) {
  add(std::span<const std::byte>(static_cast<const std::byte*>(data), size));
}

std::uint64_t hash_file(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "cannot open file");
  Hasher h;
  std::vector<char> buffer(1 << 16);
  while (f) {
    f.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    h.add(buffer.data(), static_cast<std::size_t>(f.gcount()));
  }
  return h.value();
}

std::string to_hex(std::uint64_t value) {
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(value));
  return s;
}

}  // namespace throng
