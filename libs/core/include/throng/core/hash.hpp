#pragma once
// Content hashing for caches and file provenance (not cryptographic).

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace throng {

// 64-bit FNV-1a, incremental.
class Hasher {
 public:
  void add(std::span<const std::byte> bytes);
  void add(const void* data, std::size_t size);
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

std::uint64_t hash_file(const std::filesystem::path& path);  // throws InputError
std::string to_hex(std::uint64_t value);

}  // namespace throng
