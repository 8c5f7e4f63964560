throng_add_library(crowd
  src/agent_state.cpp)
target_link_libraries(throng_crowd PUBLIC throng::core)
