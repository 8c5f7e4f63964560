#include "throng/scenario/bake_config.hpp"

#include "throng/core/error.hpp"

#include <toml++/toml.h>

#include <functional>
#include <map>

namespace throng::scenario {

namespace {

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

class TableReader {
 public:
  TableReader(const std::filesystem::path& path, const toml::table& table) : path_(path), table_(table) {}

  [[noreturn]] void fail(const toml::node& node, const std::string& key, const std::string& why) const {
    throw InputError(path_, "bake." + key + ": " + why, line_of(node));
  }

  double number(const toml::node& node, const std::string& key) const {
    if (auto v = node.value<double>()) return *v;  // integers convert too
    fail(node, key, "expected a number");
  }

  std::string text(const toml::node& node, const std::string& key) const {
    if (auto v = node.value<std::string>()) return *v;
    fail(node, key, "expected a string");
  }

  std::int64_t integer(const toml::node& node, const std::string& key) const {
    if (auto v = node.as_integer()) return v->get();
    fail(node, key, "expected an integer");
  }

  std::vector<Vec3> points(const toml::node& node, const std::string& key) const {
    const toml::array* list = node.as_array();
    if (!list) fail(node, key, "expected an array of [x, y] or [x, y, z] points");
    std::vector<Vec3> out;
    for (const toml::node& item : *list) {
      const toml::array* p = item.as_array();
      if (!p || p->size() < 2 || p->size() > 3) fail(item, key, "each seed is [x, y] or [x, y, z] in metres");
      Vec3 v(0, 0, 0);
      for (std::size_t i = 0; i < p->size(); ++i) v[static_cast<int>(i)] = number(*p->get(i), key);
      out.push_back(v);
    }
    return out;
  }

 private:
  const std::filesystem::path& path_;
  const toml::table& table_;
};

}  // namespace

BakeConfig read_bake_config(const std::filesystem::path& path, BakeConfig base) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such file");
  toml::table document;
  try {
    document = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw InputError(path, std::string(e.description()), static_cast<int>(e.source().begin.line));
  }
  const toml::node* bake_node = document.get("bake");
  if (!bake_node) return base;
  const toml::table* bake = bake_node->as_table();
  if (!bake) throw InputError(path, "bake: expected a table", line_of(*bake_node));

  TableReader r(path, *bake);
  navmesh::BakeParams& p = base.params;
  using Setter = std::function<void(const toml::node&, const std::string&)>;
  const std::map<std::string, Setter> setters = {
      {"up", [&](auto& n, auto& k) { base.import.up = mesh::parse_up_axis(r.text(n, k)); }},
      {"scale", [&](auto& n, auto& k) { base.import.scale = r.number(n, k); }},
      {"step_height", [&](auto& n, auto& k) { p.step_height = r.number(n, k); }},
      {"head_height", [&](auto& n, auto& k) { p.head_height = r.number(n, k); }},
      {"max_slope_deg", [&](auto& n, auto& k) { p.max_slope_deg = r.number(n, k); }},
      {"cell_size", [&](auto& n, auto& k) { p.cell_size = r.number(n, k); }},
      {"min_region_area", [&](auto& n, auto& k) { p.min_region_area = r.number(n, k); }},
      {"min_region_fraction", [&](auto& n, auto& k) { p.min_region_fraction = r.number(n, k); }},
      {"collinear_angle_deg", [&](auto& n, auto& k) { p.collinear_angle_deg = r.number(n, k); }},
      {"collinear_distance", [&](auto& n, auto& k) { p.collinear_distance = r.number(n, k); }},
      {"key_points", [&](auto& n, auto& k) { p.key_points = static_cast<int>(r.integer(n, k)); }},
      {"agent_radius", [&](auto& n, auto& k) { p.agent_radius = r.number(n, k); }},
      {"max_node_boundary_keys", [&](auto& n, auto& k) { p.max_node_boundary_keys = static_cast<int>(r.integer(n, k)); }},
      {"seeds", [&](auto& n, auto& k) { p.seeds = r.points(n, k); }},
  };
  for (const auto& [key, node] : *bake) {
    const std::string name(key.str());
    const auto it = setters.find(name);
    if (it == setters.end()) r.fail(node, name, "unknown key");
    try {
      it->second(node, name);
    } catch (const InputError& e) {
      if (!e.file().empty()) throw;
      r.fail(node, name, e.message());
    }
  }
  // Limits are checked once everything is read, and reported on the table.
  try {
    navmesh::check(p);
    if (!(base.import.scale > 0)) throw InputError("bake.scale must be > 0");
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(path, e.message(), line_of(*bake_node));
  }
  return base;
}

}  // namespace throng::scenario
