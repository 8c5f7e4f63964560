# The Recast baseline of `throng bench bake` and the Detour baseline of
# `throng bench path`: Recast and Detour are linked into these two programs
# only, never into throng, which finds them through THRONG_RECAST_BAKE_EXE and
# THRONG_DETOUR_PATH_EXE (apps/throng/CMakeLists.txt).
find_package(Recast)
if(Recast_FOUND)
  add_executable(throng-recast-bake recast_bake.cpp)
  target_link_libraries(throng-recast-bake PRIVATE throng::mesh Recast::Recast nlohmann_json::nlohmann_json)
  throng_set_warnings(throng-recast-bake)

  add_executable(throng-detour-path detour_path.cpp)
  target_link_libraries(throng-detour-path PRIVATE throng::mesh Recast::Recast Recast::Detour nlohmann_json::nlohmann_json)
  throng_set_warnings(throng-detour-path)
else()
  message(STATUS "librecast-dev not found: throng bench bake and bench path run without their Recast/Detour baselines")
endif()
