# The bake: one file per stage (see include/throng/navmesh/bake.hpp).
set(THRONG_NAVMESH_SOURCES
  src/bake_params.cpp
  src/bake_context.cpp
  src/slice.cpp
  src/slice_rays.cpp
  src/slice_levels.cpp
  src/slice_obstacles.cpp
  src/slice_borders.cpp
  src/navigable_area.cpp
  src/refine_bottlenecks.cpp
  src/merge_cells.cpp
  src/cells.cpp
  src/topology.cpp
  src/abstraction.cpp
  src/roadmap.cpp
  src/navmesh_file.cpp
  src/measure.cpp
  src/cell_boundaries.cpp
  src/bake.cpp)
throng_add_library(navmesh ${THRONG_NAVMESH_SOURCES})
target_link_libraries(throng_navmesh PUBLIC throng::core throng::mesh PRIVATE embree TBB::tbb)
# CGAL only in the two triangulation stages: its headers are slow to compile.
target_link_libraries(throng_navmesh PRIVATE CGAL::CGAL)
