# throng-assetgen builds the scene models. The building is small and
# committed under assets/ (a test checks it is up to date); the stadium and
# the city are large, so the build generates them into build/assets/, and
# the validation tests' models beside them (scenes/validation/).
add_executable(throng-assetgen
  assetgen/main.cpp
  assetgen/model_builder.cpp
  assetgen/building.cpp
  assetgen/stadium.cpp
  assetgen/city.cpp
  assetgen/validation.cpp)
target_link_libraries(throng-assetgen PRIVATE nlohmann_json::nlohmann_json CLI11::CLI11)
throng_set_warnings(throng-assetgen)

set(THRONG_ASSET_SEED 1 CACHE STRING "Seed of the generated scene models")
add_custom_command(
  OUTPUT ${THRONG_GENERATED_ASSETS}/stadium.glb ${THRONG_GENERATED_ASSETS}/stadium_seats.csv
  COMMAND ${CMAKE_COMMAND} -E make_directory ${THRONG_GENERATED_ASSETS}
  COMMAND throng-assetgen stadium --seed ${THRONG_ASSET_SEED} -o ${THRONG_GENERATED_ASSETS}/stadium.glb
          --seats ${THRONG_GENERATED_ASSETS}/stadium_seats.csv
  DEPENDS throng-assetgen
  COMMENT "Generating the stadium model")
add_custom_command(
  OUTPUT ${THRONG_GENERATED_ASSETS}/city.glb
  COMMAND ${CMAKE_COMMAND} -E make_directory ${THRONG_GENERATED_ASSETS}
  COMMAND throng-assetgen city --seed ${THRONG_ASSET_SEED} -o ${THRONG_GENERATED_ASSETS}/city.glb
  DEPENDS throng-assetgen
  COMMENT "Generating the city model")
set(THRONG_VALIDATION_MODELS
  rimea-01-corridor.glb rimea-06-corner.glb rimea-10-exits.glb rimea-11-choice.glb rimea-12-bottleneck.glb
  counterflow-corridor.glb
  door-flow-080.glb door-flow-100.glb door-flow-120.glb door-flow-140.glb door-flow-160.glb)
list(TRANSFORM THRONG_VALIDATION_MODELS PREPEND ${THRONG_GENERATED_ASSETS}/)
add_custom_command(
  OUTPUT ${THRONG_VALIDATION_MODELS}
  COMMAND throng-assetgen validation -o ${THRONG_GENERATED_ASSETS}
  DEPENDS throng-assetgen
  COMMENT "Generating the validation models")
add_custom_target(throng-assets ALL DEPENDS
  ${THRONG_GENERATED_ASSETS}/stadium.glb ${THRONG_GENERATED_ASSETS}/stadium_seats.csv
  ${THRONG_GENERATED_ASSETS}/city.glb ${THRONG_VALIDATION_MODELS})
