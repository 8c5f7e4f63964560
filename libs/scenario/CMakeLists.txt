throng_add_library(scenario
  src/bake_config.cpp
  src/distribution.cpp
  src/regions.cpp
  src/seats_file.cpp
  src/toml_table.cpp
  src/scene.cpp
  src/scene_settings.cpp
  src/scene_render.cpp
  src/scene_shapes.cpp
  src/scene_profiles.cpp
  src/scene_goals.cpp
  src/scene_spawners.cpp
  src/scene_capacity.cpp
  src/scene_overrides.cpp
  src/scene_world.cpp
  src/spawn_placement.cpp
  src/scene_runtime.cpp
  src/open_scenarios.cpp)
# Scenes become the runtime's plain spec and world: scenario sits above runtime.
target_link_libraries(throng_scenario PUBLIC throng::core throng::mesh throng::navmesh throng::planning throng::crowd throng::runtime
                                      PRIVATE tomlplusplus::tomlplusplus TBB::tbb)
