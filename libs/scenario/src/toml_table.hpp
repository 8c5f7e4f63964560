#pragma once
// Reading one TOML table of a scene file: typed getters whose errors are one
// InputError naming the file, the line and the key path ("spawner.count").
// Private to the scenario library.

#include "throng/core/error.hpp"
#include "throng/core/geometry.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace throng::scenario::detail {

int line_of(const toml::node& node);

class TomlTable {
 public:
  // `path` is the key path of the table itself ("" for the document root).
  TomlTable(const std::filesystem::path& file, const toml::table& table, std::string path);

  const std::filesystem::path& file() const { return *file_; }
  const toml::table& table() const { return *table_; }
  int line() const { return line_of(*table_); }
  // "spawner.count" for key "count" of table "spawner".
  std::string key_path(std::string_view key) const;

  // Throws "PATH.KEY: unknown key" for the first key not in `allowed`.
  void allow_only(std::initializer_list<std::string_view> allowed) const;

  const toml::node* find(std::string_view key) const { return table_->get(key); }
  bool has(std::string_view key) const { return find(key) != nullptr; }
  // Line of the key's value, or of the table when the key is absent.
  int line_of_key(std::string_view key) const;

  [[noreturn]] void fail(std::string_view key, const std::string& why) const;
  [[noreturn]] void fail_at(const toml::node& node, std::string_view key, const std::string& why) const;
  [[noreturn]] void fail_table(const std::string& why) const;  // "PATH: why" at the table's line

  // Absent keys give nullopt (or the fallback); present ones of the wrong
  // type, or not finite, throw.
  std::optional<double> number(std::string_view key) const;
  double number(std::string_view key, double fallback) const { return number(key).value_or(fallback); }
  std::optional<std::int64_t> integer(std::string_view key) const;
  std::optional<std::string> text(std::string_view key) const;
  std::optional<bool> boolean(std::string_view key) const;
  std::optional<Vec2> point(std::string_view key) const;                // [x, y]
  std::optional<std::vector<Vec2>> points(std::string_view key) const;  // [[x, y], ...]
  std::optional<std::vector<std::string>> texts(std::string_view key) const;
  std::optional<TomlTable> subtable(std::string_view key) const;  // a table or an inline table
  // [[key]] entries; a plain [key] table is an error.
  std::vector<TomlTable> table_array(std::string_view key) const;

  // Integer checks that keep the key in the message.
  std::optional<std::int64_t> integer_at_least(std::string_view key, std::int64_t minimum) const;
  // A number that must be > 0 (`strict`) or >= 0.
  std::optional<double> positive(std::string_view key, bool strict = true) const;

 private:
  const std::filesystem::path* file_;
  const toml::table* table_;
  std::string path_;
};

// Parses a file; a syntax error becomes an InputError at its line.
toml::table parse_toml_file(const std::filesystem::path& file);

// Formatting numbers in messages: shortest form that reads back the same.
std::string format_number(double value);
// Derived quantities (areas, gaps): three significant digits.
std::string format_measure(double value);

}  // namespace throng::scenario::detail
