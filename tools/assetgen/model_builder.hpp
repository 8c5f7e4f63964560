#pragma once
// Accumulates named, coloured objects of triangles and writes them as a
// binary glTF 2.0 file (.glb). World coordinates are metres with Z up; the
// writer converts to glTF's Y-up convention, so a loader told "up = y" gets
// the original coordinates back.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace throng::assetgen {

struct P2 {
  double x = 0, y = 0;
};
struct P3 {
  double x = 0, y = 0, z = 0;
};
struct Rgb {
  float r = 1, g = 1, b = 1;
};

// Deterministic across compilers: uses only the std::mt19937_64 engine, never
// the standard distributions (their output is implementation-defined).
class Random {
 public:
  explicit Random(std::uint64_t seed);
  double uniform();                        // [0, 1)
  double uniform(double lo, double hi);    // [lo, hi)
  int integer(int lo, int hi);             // [lo, hi] inclusive
  bool chance(double p);                   // true with probability p
 private:
  std::uint64_t state_[4];
  std::uint64_t next();
};

class ModelBuilder {
 public:
  // Returns the index of the material called `name`, creating it if new.
  int material(const std::string& name, Rgb base_colour);

  // Starts a new named object (a glTF node with its own mesh). Geometry added
  // afterwards belongs to it. Names need not be unique, but should be.
  void begin_object(const std::string& name, int material);

  // Counter-clockwise when seen from the side the face looks at.
  void triangle(P3 a, P3 b, P3 c);
  void quad(P3 a, P3 b, P3 c, P3 d);

  // Closed axis-aligned box (12 triangles).
  void box(P3 min, P3 max);
  // Closed box of the given thickness centred on segment a-b, from z0 to z1.
  void wall(P2 a, P2 b, double thickness, double z0, double z1);
  // Closed vertical prism over a simple polygon (either orientation, may be
  // non-convex); caps are ear-clipped.
  void prism(std::span<const P2> footprint, double z0, double z1);
  // Horizontal rectangle facing up.
  void floor_rect(P2 min, P2 max, double z);

  std::size_t triangle_count() const;
  std::size_t object_count() const { return objects_.size(); }

  // Throws std::runtime_error when the file cannot be written.
  void write_glb(const std::filesystem::path& path) const;

 private:
  struct Object {
    std::string name;
    int material = 0;
    std::vector<float> positions;        // xyz, Z up
    std::vector<std::uint32_t> indices;  // triangles
  };
  struct Material {
    std::string name;
    Rgb colour;
  };
  Object& current();
  std::vector<Material> materials_;
  std::vector<Object> objects_;
};

// Ear clipping of a simple polygon; returns index triples, counter-clockwise.
std::vector<std::uint32_t> triangulate_polygon(std::span<const P2> polygon);

}  // namespace throng::assetgen
