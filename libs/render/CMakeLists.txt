throng_add_library(render
  src/image.cpp
  src/png_writer.cpp
  src/colormap.cpp
  src/top_down.cpp
  src/canvas.cpp
  src/navmesh_picture.cpp)
target_link_libraries(throng_render PUBLIC throng::core throng::mesh throng::navmesh PRIVATE PNG::PNG)
