throng_add_library(render
  src/image.cpp
  src/png_writer.cpp
  src/colormap.cpp
  src/top_down.cpp)
target_link_libraries(throng_render PUBLIC throng::core throng::mesh PRIVATE PNG::PNG)
