throng_add_library(render
  src/image.cpp
  src/png_writer.cpp
  src/colormap.cpp
  src/top_down.cpp
  src/canvas.cpp
  src/navmesh_picture.cpp
  src/text.cpp
  src/legend.cpp
  src/chart.cpp
  src/run_plots.cpp
  src/frame_sink.cpp
  src/video_pipe.cpp
  src/gl_context.cpp
  src/frame_renderer.cpp
  src/camera.cpp
  src/scene_drawing.cpp
  src/crowd_renderer.cpp
  src/frame_check.cpp)
find_package(Threads REQUIRED)
target_link_libraries(throng_render
  PUBLIC throng::core throng::mesh throng::navmesh throng::runtime throng::scenario throng::output
  PRIVATE PNG::PNG Freetype::Freetype OSMesa::OSMesa Threads::Threads nlohmann_json::nlohmann_json)
# The font text is drawn with when $THRONG_FONT is not set (fonts-dejavu-core).
target_compile_definitions(throng_render PRIVATE
  THRONG_DEFAULT_FONT="/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")
