#include "toml_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace throng::scenario::detail {

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

TomlTable::TomlTable(const std::filesystem::path& file, const toml::table& table, std::string path)
    : file_(&file), table_(&table), path_(std::move(path)) {}

std::string TomlTable::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void TomlTable::allow_only(std::initializer_list<std::string_view> allowed) const {
  for (const auto& [key, node] : *table_) {
    const std::string_view name = key.str();
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) fail_at(node, name, "unknown key");
  }
}

int TomlTable::line_of_key(std::string_view key) const {
  const toml::node* node = find(key);
  return node ? line_of(*node) : line();
}

void TomlTable::fail(std::string_view key, const std::string& why) const {
  throw InputError(*file_, key_path(key) + ": " + why, line_of_key(key));
}

void TomlTable::fail_at(const toml::node& node, std::string_view key, const std::string& why) const {
  throw InputError(*file_, key_path(key) + ": " + why, line_of(node));
}

void TomlTable::fail_table(const std::string& why) const {
  throw InputError(*file_, (path_.empty() ? std::string("scene") : path_) + ": " + why, line());
}

std::optional<double> TomlTable::number(std::string_view key) const {
  const toml::node* node = find(key);
  if (!node) return std::nullopt;
  const std::optional<double> v = node->value<double>();  // integers convert too
  if (!v || node->is_boolean()) fail_at(*node, key, "expected a number");
  if (!std::isfinite(*v)) fail_at(*node, key, "must be finite");
  return v;
}

std::optional<std::int64_t> TomlTable::integer(std::string_view key) const {
  const toml::node* node = find(key);
  if (!node) return std::nullopt;
  if (const auto* v = node->as_integer()) return v->get();
  fail_at(*node, key, "expected an integer");
}

std::optional<std::string> TomlTable::text(std::string_view key) const {
  const toml::node* node = find(key);
  if (!node) return std::nullopt;
  if (const auto* v = node->as_string()) return v->get();
  fail_at(*node, key, "expected a string");
}

std::optional<bool> TomlTable::boolean(std::string_view key) const {
  const toml::node* node = find(key);
  if (!node) return std::nullopt;
  if (const auto* v = node->as_boolean()) return v->get();
  fail_at(*node, key, "expected true or false");
}

namespace {
std::optional<Vec2> as_point(const toml::node& node) {
  const toml::array* a = node.as_array();
  if (!a || a->size() != 2) return std::nullopt;
  Vec2 p;
  for (std::size_t i = 0; i < 2; ++i) {
    const toml::node& c = *a->get(i);
    const std::optional<double> v = c.value<double>();
    if (!v || c.is_boolean() || !std::isfinite(*v)) return std::nullopt;
    p[static_cast<int>(i)] = *v;
  }
  return p;
}
}  // namespace

std::optional<Vec2> TomlTable::point(std::string_view key) const {
  const toml::node* node = find(key);
  if (!node) return std::nullopt;
  if (auto p = as_point(*node)) return p;
  fail_at(*node, key, "expected a point [x, y] in metres");
}

std::optional<std::vector<Vec2>> TomlTable::points(std::string_view key) const {
  const toml::node* node = find(key);
  if (!node) return std::nullopt;
  const toml::array* list = node->as_array();
  if (!list) fail_at(*node, key, "expected an array of points [[x, y], ...] in metres");
  std::vector<Vec2> out;
  for (const toml::node& item : *list) {
    const std::optional<Vec2> p = as_point(item);
    if (!p) fail_at(item, key, "expected an array of points [[x, y], ...] in metres");
    out.push_back(*p);
  }
  return out;
}

std::optional<std::vector<std::string>> TomlTable::texts(std::string_view key) const {
  const toml::node* node = find(key);
  if (!node) return std::nullopt;
  const toml::array* list = node->as_array();
  if (!list) fail_at(*node, key, "expected an array of strings");
  std::vector<std::string> out;
  for (const toml::node& item : *list) {
    const auto* s = item.as_string();
    if (!s) fail_at(item, key, "expected an array of strings");
    out.push_back(s->get());
  }
  return out;
}

std::optional<TomlTable> TomlTable::subtable(std::string_view key) const {
  const toml::node* node = find(key);
  if (!node) return std::nullopt;
  const toml::table* t = node->as_table();
  if (!t) fail_at(*node, key, "expected a table");
  return TomlTable(*file_, *t, key_path(key));
}

std::vector<TomlTable> TomlTable::table_array(std::string_view key) const {
  std::vector<TomlTable> out;
  const toml::node* node = find(key);
  if (!node) return out;
  const toml::array* list = node->as_array();
  if (!list || !list->is_array_of_tables())
    fail_at(*node, key, "expected [[" + std::string(key) + "]] tables (an array of tables)");
  for (const toml::node& item : *list) out.emplace_back(*file_, *item.as_table(), key_path(key));
  return out;
}

std::optional<std::int64_t> TomlTable::integer_at_least(std::string_view key, std::int64_t minimum) const {
  const std::optional<std::int64_t> v = integer(key);
  if (v && *v < minimum) fail(key, "must be >= " + std::to_string(minimum) + ", got " + std::to_string(*v));
  return v;
}

std::optional<double> TomlTable::positive(std::string_view key, bool strict) const {
  const std::optional<double> v = number(key);
  if (v && (strict ? !(*v > 0) : !(*v >= 0)))
    fail(key, std::string(strict ? "must be > 0" : "must be >= 0") + ", got " + format_number(*v));
  return v;
}

toml::table parse_toml_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file, "no such file");
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(file, std::string(e.description()), static_cast<int>(e.source().begin.line));
  }
}

std::string format_number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string format_measure(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

}  // namespace throng::scenario::detail
