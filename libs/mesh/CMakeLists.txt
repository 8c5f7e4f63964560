throng_add_library(mesh
  src/triangle_mesh.cpp
  src/load_model.cpp)
target_link_libraries(throng_mesh PUBLIC throng::core PRIVATE assimp::assimp)
