configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/throng_version.hpp @ONLY)

add_executable(throng
  main.cpp
  inspect_command.cpp
  inspect_navmesh.cpp
  bake_command.cpp
  pending_command.cpp)
target_include_directories(throng PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(throng PRIVATE throng::core throng::mesh throng::navmesh throng::scenario throng::render CLI11::CLI11 nlohmann_json::nlohmann_json)
throng_set_warnings(throng)
install(TARGETS throng RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
