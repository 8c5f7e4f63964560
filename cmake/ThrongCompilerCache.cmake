# Use ccache when it is installed: a warm rebuild takes about a second.
find_program(THRONG_CCACHE ccache)
if(THRONG_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${THRONG_CCACHE}")
endif()
