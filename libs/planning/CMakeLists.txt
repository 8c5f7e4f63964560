# Path planning over a baked navmesh.
throng_add_library(planning
  src/cell_locator.cpp
  src/flat_astar.cpp
  src/hierarchical_astar.cpp
  src/corridor.cpp
  src/goal_field.cpp
  src/steering.cpp)
target_link_libraries(throng_planning PUBLIC throng::core throng::navmesh)
