// [[profile]] tables and the distributions of their per-agent quantities.
#include "scene_reading.hpp"

namespace throng::scenario::detail {

namespace {

Distribution read_distribution_table(const TomlTable& d) {
  const std::optional<std::string> kind = d.text("kind");
  if (!kind) d.fail("kind", "required: \"constant\", \"normal\" or \"uniform\"");
  Distribution out;
  if (*kind == "constant") {
    d.allow_only({"kind", "value"});
    const std::optional<double> value = d.number("value");
    if (!value) d.fail("value", "required for a constant");
    return constant(*value);
  }
  if (*kind == "normal") {
    d.allow_only({"kind", "mean", "sd", "min", "max"});
    out.kind = DistributionKind::normal;
    const std::optional<double> mean = d.number("mean");
    if (!mean) d.fail("mean", "required for a normal distribution");
    if (!d.has("sd")) d.fail("sd", "required for a normal distribution");
    out.mean = *mean;
    out.sd = *d.positive("sd", false);
    out.min = d.number("min", out.min);
    out.max = d.number("max", out.max);
  } else if (*kind == "uniform") {
    d.allow_only({"kind", "min", "max"});
    out.kind = DistributionKind::uniform;
    if (!d.has("min")) d.fail("min", "required for a uniform distribution");
    if (!d.has("max")) d.fail("max", "required for a uniform distribution");
    out.min = *d.number("min");
    out.max = *d.number("max");
  } else {
    d.fail("kind", "expected one of \"constant\", \"normal\", \"uniform\", got \"" + *kind + "\"");
  }
  if (out.min > out.max)
    d.fail("min", "must be <= max (" + format_number(out.min) + " > " + format_number(out.max) + ")");
  return out;
}

// A number (a constant) or a { kind = ... } table, whose every draw must be > 0.
std::optional<Distribution> read_positive_distribution(const TomlTable& t, std::string_view key) {
  const toml::node* node = t.find(key);
  if (!node) return std::nullopt;
  if (!node->is_table()) {
    if (!node->is_number()) t.fail(key, "expected a number or a distribution { kind = \"normal\", ... }");
    const double value = *t.number(key);
    if (!(value > 0)) t.fail(key, "must be > 0, got " + format_number(value));
    return constant(value);
  }
  const TomlTable d = *t.subtable(key);
  const Distribution out = read_distribution_table(d);
  if (out.kind == DistributionKind::constant && !(out.mean > 0))
    d.fail("value", "must be > 0, got " + format_number(out.mean));
  if (out.kind != DistributionKind::constant && !(out.min > 0)) {
    if (!d.has("min")) d.fail("min", "required > 0: every draw of " + t.key_path(key) + " must be > 0");
    d.fail("min", "must be > 0, got " + format_number(out.min));
  }
  return out;
}

ProfileSpec read_profile(const TomlTable& t, const std::vector<std::string>& taken) {
  t.allow_only({"name", "radius", "preferred_speed", "max_speed", "max_acceleration", "trajectory_threshold_deg",
                "personal_space_m"});
  ProfileSpec p;
  p.name = read_name(t, taken);
  p.radius = read_positive_distribution(t, "radius").value_or(p.radius);
  p.preferred_speed = read_positive_distribution(t, "preferred_speed").value_or(p.preferred_speed);
  if (const auto max_speed = read_positive_distribution(t, "max_speed")) {
    p.max_speed = *max_speed;
    if (p.max_speed.highest() < p.preferred_speed.lowest())
      t.fail("max_speed", "every draw (at most " + format_number(p.max_speed.highest()) +
                              " m/s) is below the preferred speed (at least " +
                              format_number(p.preferred_speed.lowest()) + " m/s)");
  }
  p.max_acceleration = t.positive("max_acceleration").value_or(p.max_acceleration);
  if (const auto threshold = t.positive("trajectory_threshold_deg", false)) {
    if (!(*threshold < 180)) t.fail("trajectory_threshold_deg", "must be < 180, got " + format_number(*threshold));
    p.trajectory_threshold_deg = *threshold;
  }
  p.personal_space_m = t.positive("personal_space_m", false).value_or(p.personal_space_m);
  return p;
}

}  // namespace

std::vector<ProfileSpec> read_profiles(const TomlTable& root) {
  std::vector<ProfileSpec> profiles;
  std::vector<std::string> names;
  for (const TomlTable& t : root.table_array("profile")) {
    profiles.push_back(read_profile(t, names));
    names.push_back(profiles.back().name);
  }
  if (profiles.empty()) {
    profiles.emplace_back();
    profiles.back().name = "default";
  }
  return profiles;
}

}  // namespace throng::scenario::detail
