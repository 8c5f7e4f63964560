#include "commands.hpp"

#include "throng/core/error.hpp"
#include "throng/core/hash.hpp"
#include "throng/core/log.hpp"
#include "throng/core/timer.hpp"
#include "throng/navmesh/navmesh_file.hpp"
#include "throng/render/top_down.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <set>

namespace throng::app {

namespace {

struct ExitMarker {
  std::string name;
  Aabb3 box;
};

struct ModelSummary {
  std::size_t file_bytes = 0;
  std::uint64_t file_hash = 0;
  std::size_t vertices = 0, triangles = 0, objects = 0, materials = 0;
  Aabb3 bounds;
  double up_facing_area_m2 = 0;  // area of triangles facing up within 45 degrees
  std::vector<ExitMarker> exits;
  double load_seconds = 0;
};

ModelSummary summarize(const mesh::TriangleMesh& mesh) {
  ModelSummary s;
  s.vertices = mesh.positions.size();
  s.triangles = mesh.triangle_count();
  s.objects = mesh.objects.size();
  std::set<std::string> materials;
  for (const auto& o : mesh.objects) materials.insert(o.material);
  s.materials = materials.size();
  s.bounds = mesh.bounds();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (mesh.normal(t).z() >= std::cos(M_PI / 4)) s.up_facing_area_m2 += mesh.area(t);
  std::vector<int> exit_of_object(mesh.objects.size(), -1);
  for (std::uint32_t o : mesh.objects_named("exit")) {
    exit_of_object[o] = static_cast<int>(s.exits.size());
    s.exits.push_back({mesh.objects[o].name, {}});
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (const int e = exit_of_object[mesh.triangle_object[t]]; e >= 0)
      for (std::uint32_t i : mesh.triangles[t]) s.exits[e].box.add(mesh.positions[i].cast<double>());
  return s;
}

nlohmann::json to_json(const InspectOptions& options, const ModelSummary& s) {
  auto vec = [](const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json exits = nlohmann::json::array();
  for (const auto& e : s.exits)
    exits.push_back({{"name", e.name}, {"center", vec(e.box.center())}, {"size", vec(e.box.size())}});
  return {{"file", options.input.string()},
          {"kind", "model"},
          {"file_bytes", s.file_bytes},
          {"file_hash", to_hex(s.file_hash)},
          {"vertices", s.vertices},
          {"triangles", s.triangles},
          {"objects", s.objects},
          {"materials", s.materials},
          {"bbox", {{"min", vec(s.bounds.min)}, {"max", vec(s.bounds.max)}}},
          {"size_m", vec(s.bounds.size())},
          {"up_facing_area_m2", s.up_facing_area_m2},
          {"exits", exits},
          {"load_seconds", s.load_seconds}};
}

void print_text(const InspectOptions& options, const ModelSummary& s) {
  const Vec3 size = s.bounds.size();
  std::printf("%s\n", options.input.string().c_str());
  std::printf("  file        %zu bytes, hash %s, loaded in %.2f s\n", s.file_bytes, to_hex(s.file_hash).c_str(),
              s.load_seconds);
  std::printf("  geometry    %zu triangles, %zu vertices, %zu objects, %zu materials\n", s.triangles, s.vertices,
              s.objects, s.materials);
  std::printf("  bounds      (%.2f, %.2f, %.2f) .. (%.2f, %.2f, %.2f) m\n", s.bounds.min.x(), s.bounds.min.y(),
              s.bounds.min.z(), s.bounds.max.x(), s.bounds.max.y(), s.bounds.max.z());
  std::printf("  size        %.2f x %.2f x %.2f m\n", size.x(), size.y(), size.z());
  std::printf("  up-facing   %.1f m2 of surfaces within 45 degrees of horizontal\n", s.up_facing_area_m2);
  std::printf("  exits       %zu marker object(s)\n", s.exits.size());
  for (const auto& e : s.exits) {
    const Vec3 c = e.box.center(), d = e.box.size();
    std::printf("    %-18s at (%.2f, %.2f), %.2f x %.2f m\n", e.name.c_str(), c.x(), c.y(), d.x(), d.y());
  }
}

}  // namespace

int run_inspect(const InspectOptions& options) {
  if (options.input.extension() == ".navmesh" || navmesh::is_navmesh_file(options.input))
    return inspect_navmesh(options);
  Stopwatch watch;
  const mesh::TriangleMesh mesh = mesh::load_model(options.input, options.import);
  ModelSummary summary = summarize(mesh);
  summary.load_seconds = watch.seconds();
  summary.file_bytes = std::filesystem::file_size(options.input);
  summary.file_hash = hash_file(options.input);

  if (options.png) {
    render::TopDownOptions draw;
    draw.max_size = options.png_size;
    Stopwatch draw_watch;
    const render::TopDownView view = render::render_top_down(mesh, draw);
    render::write_png(view.image, *options.png);
    log::info("wrote ", options.png->string(), " (", view.image.width, "x", view.image.height, " px, ",
              view.metres_per_pixel, " m/px, ", static_cast<int>(draw_watch.milliseconds()), " ms)");
  }
  if (options.json)
    std::cout << to_json(options, summary).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  else if (log::level() != log::Level::error)
    print_text(options, summary);
  return exit_ok;
}

}  // namespace throng::app
