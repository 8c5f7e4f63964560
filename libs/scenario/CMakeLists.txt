throng_add_library(scenario
  src/bake_config.cpp)
target_link_libraries(throng_scenario PUBLIC throng::core throng::mesh throng::navmesh PRIVATE tomlplusplus::tomlplusplus)
