# CGAL is compiled only in the triangulation's build and exact fallback
# (its headers are slow and it adds -frounding-math): an object library
# whose objects go into throng_crowd.
add_library(throng_crowd_cgal OBJECT src/delaunay_build.cpp)
target_include_directories(throng_crowd_cgal PRIVATE include)
target_link_libraries(throng_crowd_cgal PRIVATE throng::core CGAL::CGAL)
set_target_properties(throng_crowd_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)
throng_set_warnings(throng_crowd_cgal)

throng_add_library(crowd
  src/agent_state.cpp
  src/model_names.cpp
  src/walls.cpp
  src/nearest_neighbours.cpp
  src/kinetic_delaunay.cpp
  src/clearpath.cpp
  src/clearpath_pieces.cpp
  src/clearpath_solve.cpp
  src/clearpath_simd.cpp
  src/pclearpath.cpp
  src/orca.cpp
  src/reactive.cpp
  src/avoidance.cpp
  src/clearance.cpp
  src/collisions.cpp
  src/density_speed.cpp
  src/keep_right.cpp
  $<TARGET_OBJECTS:throng_crowd_cgal>)
target_link_libraries(throng_crowd PUBLIC throng::core PRIVATE TBB::tbb)
# Only the SIMD kernel is built for AVX2; it runs when the CPU has it
# (checked at run time), the scalar path otherwise.
set_source_files_properties(src/clearpath_simd.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
