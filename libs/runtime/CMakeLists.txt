# The crowd step as a pipeline of systems over plain data (no file I/O):
# src/systems.hpp lists them, src/simulation.cpp runs them in order.
throng_add_library(runtime
  src/world.cpp
  src/goal_fields.cpp
  src/peak_density.cpp
  src/behaviour_metrics.cpp
  src/release_system.cpp
  src/exit_choice_system.cpp
  src/path_planning_system.cpp
  src/preferred_velocity_system.cpp
  src/neighbour_system.cpp
  src/motion_systems.cpp
  src/exit_system.cpp
  src/metrics_system.cpp
  src/simulation.cpp)
target_link_libraries(throng_runtime PUBLIC throng::core throng::navmesh throng::planning throng::crowd
                                     PRIVATE TBB::tbb)
