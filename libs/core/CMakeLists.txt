throng_add_library(core
  src/binary_io.cpp
  src/error.cpp
  src/hash.cpp
  src/log.cpp
  src/polygon.cpp
  src/predicates.cpp
  src/progress.cpp
  src/rng.cpp)
target_link_libraries(throng_core PUBLIC Eigen3::Eigen)
# CGAL stays private: its headers are slow to compile and it adds -frounding-math.
target_link_libraries(throng_core PRIVATE CGAL::CGAL)
