# The validation tests (RiMEA 3.0, door flow) behind `throng validate`.
throng_add_library(validation
  src/statistics.cpp
  src/scene_trace.cpp
  src/tests_movement.cpp
  src/tests_exits.cpp
  src/tests_door_flow.cpp
  src/tests_counterflow.cpp
  src/tests_fundamental_diagram.cpp
  src/validation.cpp)
target_link_libraries(throng_validation
  PUBLIC throng::core throng::crowd throng::runtime throng::scenario throng::output
  PRIVATE throng::render nlohmann_json::nlohmann_json)
