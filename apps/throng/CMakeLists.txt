configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/throng_version.hpp @ONLY)

add_executable(throng
  main.cpp
  cli_support.cpp
  inspect_command.cpp
  inspect_navmesh.cpp
  bake_command.cpp
  path_command.cpp
  render_setup.cpp
  render_command.cpp
  run_command.cpp
  run_picture.cpp
  validate_command.cpp)
# The app's own headers (cli_support.hpp, commands.hpp, ...) for the sources in bench/ too.
target_include_directories(throng PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(throng PRIVATE throng::core throng::mesh throng::navmesh throng::planning throng::scenario throng::render throng::validation throng::crowd TBB::tbb CLI11::CLI11 nlohmann_json::nlohmann_json)
throng_set_warnings(throng)
# Where `throng bench` finds its default models and the Recast baseline in a build tree.
target_compile_definitions(throng PRIVATE
  THRONG_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  THRONG_DEFAULT_GENERATED_ASSETS="${THRONG_GENERATED_ASSETS}"
  THRONG_DEFAULT_EXTERNAL_ASSETS="${THRONG_EXTERNAL_ASSETS}"
  THRONG_RECAST_BAKE_EXE="$<$<TARGET_EXISTS:throng-recast-bake>:$<TARGET_FILE:throng-recast-bake>>"
  THRONG_DETOUR_PATH_EXE="$<$<TARGET_EXISTS:throng-detour-path>:$<TARGET_FILE:throng-detour-path>>")
install(TARGETS throng RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Every benchmark: the `throng bench` suites (compiled into throng), the
# Recast/Detour baselines and the Google Benchmark kernels.
add_subdirectory(bench)
