#pragma once
// What the validation tests share: one seed's run, model names, plot series.
#include "throng/render/chart.hpp"
#include "throng/validation/scene_trace.hpp"
#include "throng/validation/validation.hpp"

#include <string>
#include <utility>
#include <vector>

namespace throng::validation {

inline std::string model_name(crowd::LocalModel m) { return std::string(crowd::to_string(m)); }

// The scene run to its end with one model and seed, reported as progress.
inline SceneTrace run_seed(Context& c, const char* scene, crowd::LocalModel m, std::uint64_t seed) {
  c.progress(std::string(scene) + " " + model_name(m) + " seed " + std::to_string(seed));
  return run_trace(c.scene(scene), {m, seed, std::nullopt, c.options().threads, {}});
}

inline render::Series make_series(std::string name, std::vector<Vec2> points = {},
                                  render::SeriesStyle style = render::SeriesStyle::line) {
  render::Series s;
  s.name = std::move(name);
  s.points = std::move(points);
  s.style = style;
  return s;
}

}  // namespace throng::validation
