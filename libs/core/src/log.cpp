#include "throng/core/log.hpp"

#include <atomic>
#include <iostream>
#include <mutex>

namespace throng::log {

namespace {
std::atomic<Level> current{Level::warning};
std::mutex write_mutex;
}  // namespace

void set_level(Level l) { current.store(l); }
Level level() { return current.load(); }
bool enabled(Level l) { return l != Level::quiet && static_cast<int>(l) <= static_cast<int>(current.load()); }

void write(Level l, std::string_view message) {
  if (!enabled(l)) return;
  const char* prefix = l == Level::error ? "error: " : l == Level::warning ? "warning: " : "";
  std::lock_guard lock(write_mutex);
  std::cerr << prefix << message << '\n';
}

}  // namespace throng::log
