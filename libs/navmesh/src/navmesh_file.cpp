#include "throng/navmesh/navmesh_file.hpp"
#include <stdexcept>
namespace throng::navmesh {
void write_navmesh(const NavMesh&, const std::filesystem::path&) { throw std::logic_error("todo"); }
NavMesh read_navmesh(const std::filesystem::path&) { throw std::logic_error("todo"); }
bool is_navmesh_file(const std::filesystem::path&) { return false; }
}
