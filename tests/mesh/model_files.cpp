#include "model_files.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace throng::test {

std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("throng_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

void write_text(const std::filesystem::path& path, const std::string& text) { write_bytes(path, text); }

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

namespace {

std::string cube_obj(const std::string& name, double x0, int first_vertex) {
  std::ostringstream s;
  s << "o " << name << "\n";
  for (int i = 0; i < 8; ++i) s << "v " << x0 + (i & 1) << ' ' << ((i >> 1) & 1) << ' ' << ((i >> 2) & 1) << "\n";
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    s << 'f';
    for (int k : f) s << ' ' << first_vertex + k;
    s << "\n";
  }
  return s.str();
}

std::string base64(const std::string& in) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t v = (std::uint8_t(in[i]) << 16) | (std::uint8_t(in[i + 1]) << 8) | std::uint8_t(in[i + 2]);
    for (int k = 3; k >= 0; --k) out += table[(v >> (6 * k)) & 63];
  }
  if (i + 1 == in.size()) {
    const std::uint32_t v = std::uint8_t(in[i]) << 16;
    out += table[(v >> 18) & 63], out += table[(v >> 12) & 63], out += "==";
  } else if (i + 2 == in.size()) {
    const std::uint32_t v = (std::uint8_t(in[i]) << 16) | (std::uint8_t(in[i + 1]) << 8);
    out += table[(v >> 18) & 63], out += table[(v >> 12) & 63], out += table[(v >> 6) & 63], out += '=';
  }
  return out;
}

template <typename T>
void append(std::string& out, T value) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  out.append(b, sizeof(T));
}

}  // namespace

std::string two_cubes_obj() { return "# two cubes\n" + cube_obj("left", 0, 1) + cube_obj("right", 2, 9); }

std::string floor_quad_gltf(bool binary) {
  std::string bin;
  const float positions[4][3] = {{0, 0, 0}, {4, 0, 0}, {4, 0, -2}, {0, 0, -2}};
  for (const auto& p : positions)
    for (float c : p) append(bin, c);
  const std::uint16_t indices[6] = {0, 1, 2, 0, 2, 3};
  for (auto i : indices) append(bin, i);
  const std::string buffer = binary ? R"({"byteLength":60})"
                                    : R"({"byteLength":60,"uri":"data:application/octet-stream;base64,)" +
                                          base64(bin) + "\"}";
  std::string json = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],)"
                     R"("nodes":[{"name":"floor","mesh":0}],)"
                     R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0}]}],)"
                     R"("materials":[{"name":"red","pbrMetallicRoughness":{"baseColorFactor":[1,0,0,1]}}],)"
                     R"("accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3",)"
                     R"("min":[0,0,-2],"max":[4,0,0]},)"
                     R"({"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}],)"
                     R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},)"
                     R"({"buffer":0,"byteOffset":48,"byteLength":12}],)"
                     R"("buffers":[)" + buffer + "]}";
  if (!binary) return json;
  while (json.size() % 4) json += ' ';
  std::string glb;
  append(glb, std::uint32_t{0x46546C67});
  append(glb, std::uint32_t{2});
  append(glb, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  append(glb, static_cast<std::uint32_t>(json.size()));
  append(glb, std::uint32_t{0x4E4F534A});
  glb += json;
  append(glb, static_cast<std::uint32_t>(bin.size()));
  append(glb, std::uint32_t{0x004E4942});
  glb += bin;
  return glb;
}

std::string triangle_ply_ascii() {
  return "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n0 0 -1\n3 0 1 2\n";
}

std::string triangle_ply_binary() {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 0, -1}};
  for (const auto& p : v)
    for (float c : p) append(s, c);
  append(s, std::uint8_t{3});
  for (std::int32_t i = 0; i < 3; ++i) append(s, i);
  return s;
}

}  // namespace throng::test
