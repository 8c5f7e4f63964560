#pragma once
// Minimal leveled logging to stderr. The program sets the level once from
// -q / -v; libraries only emit.

#include <sstream>
#include <string_view>

namespace throng::log {

enum class Level { quiet = 0, error = 1, warning = 2, info = 3, debug = 4 };

void set_level(Level level);
Level level();
bool enabled(Level level);
void write(Level level, std::string_view message);

template <typename... Args>
void emit(Level lvl, const Args&... args) {
  if (!enabled(lvl)) return;
  std::ostringstream s;
  (s << ... << args);
  write(lvl, s.str());
}
template <typename... Args>
void info(const Args&... args) { emit(Level::info, args...); }
template <typename... Args>
void debug(const Args&... args) { emit(Level::debug, args...); }
template <typename... Args>
void warning(const Args&... args) { emit(Level::warning, args...); }

}  // namespace throng::log
