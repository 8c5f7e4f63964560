find_package(GTest REQUIRED)
include(GoogleTest)

# throng_add_test(NAME LABEL SOURCES... LIBS ...): one GoogleTest executable,
# each TEST registered with CTest under the given label.
function(throng_add_test name label)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    THRONG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    THRONG_EXTERNAL_ASSETS="${THRONG_EXTERNAL_ASSETS}"
    THRONG_GENERATED_ASSETS="${THRONG_GENERATED_ASSETS}")
  throng_set_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

throng_add_test(core_tests unit
  SOURCES core/rng_test.cpp core/predicates_test.cpp core/geometry_test.cpp core/hash_test.cpp core/binary_io_test.cpp
  LIBS throng::core)
throng_add_test(mesh_tests unit
  SOURCES mesh/load_model_test.cpp mesh/model_files.cpp
  LIBS throng::mesh)
throng_add_test(crowd_tests unit
  SOURCES crowd/agent_state_test.cpp crowd/neighbours_test.cpp crowd/clearance_test.cpp crowd/avoidance_test.cpp
    crowd/density_speed_test.cpp crowd/keep_right_test.cpp
  LIBS throng::crowd TBB::tbb)
throng_add_test(crowd_clearpath_tests unit SOURCES crowd/clearpath_test.cpp LIBS throng::crowd)
throng_add_test(crowd_orca_tests unit SOURCES crowd/orca_test.cpp LIBS throng::crowd)
throng_add_test(crowd_reactive_tests unit SOURCES crowd/reactive_test.cpp LIBS throng::crowd)
throng_add_test(crowd_delaunay_tests unit SOURCES crowd/kinetic_delaunay_test.cpp LIBS throng::crowd)
throng_add_test(crowd_collision_tests unit SOURCES crowd/collisions_test.cpp LIBS throng::crowd)
throng_add_test(runtime_tests unit SOURCES runtime/open_simulation_test.cpp runtime/behaviour_metrics_test.cpp
  LIBS throng::runtime throng::scenario TBB::tbb)
throng_add_test(crowd_pclearpath_tests unit SOURCES crowd/pclearpath_test.cpp LIBS throng::crowd)
throng_add_test(scenario_tests unit SOURCES scenario/open_scenarios_test.cpp scenario/scene_test.cpp scenario/scene_render_test.cpp scenario/runtime_test.cpp LIBS throng::scenario throng::output)
throng_add_test(scenario_output_tests unit
  SOURCES output/trajectory_file_test.cpp output/trajectory_export_test.cpp output/run_recorder_test.cpp
  LIBS throng::output throng::scenario SQLite::SQLite3)
throng_add_test(render_tests unit
  SOURCES render/top_down_test.cpp render/png_test.cpp render/frame_sink_test.cpp
    render/text_test.cpp render/chart_test.cpp render/run_plots_test.cpp render/camera_test.cpp
  LIBS throng::render throng::scenario)

throng_add_test(validation_tests unit SOURCES validation/validation_test.cpp LIBS throng::validation)

# Drawing with OSMesa (llvmpipe): kept out of the sanitizer run, where the
# driver's JIT and its allocations are not ours to check.
throng_add_test(render_gl_tests gl SOURCES render/frame_renderer_test.cpp LIBS throng::render)

throng_add_test(e2e_tests e2e
  SOURCES e2e/cli_test.cpp e2e/assets_test.cpp e2e/bake_test.cpp e2e/path_test.cpp e2e/run_test.cpp e2e/render_test.cpp e2e/validation_scenes_test.cpp e2e/validate_test.cpp e2e/run_program.cpp mesh/model_files.cpp
  LIBS throng::render throng::scenario nlohmann_json::nlohmann_json SQLite::SQLite3)
add_dependencies(e2e_tests throng throng-assetgen throng-assets)
target_compile_definitions(e2e_tests PRIVATE
  THRONG_EXE="$<TARGET_FILE:throng>" THRONG_ASSETGEN_EXE="$<TARGET_FILE:throng-assetgen>")
target_include_directories(e2e_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/mesh)

# A consumer project built against an installed Throng: the package config works.
add_test(NAME package.find_package_throng
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package -DGENERATOR=${CMAKE_GENERATOR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/package/check_package.cmake)
set_tests_properties(package.find_package_throng PROPERTIES LABELS package TIMEOUT 300)

# The bake's stages, each tested on its own through the navmesh library.
function(throng_add_navmesh_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  throng_add_test(${name} unit SOURCES ${ARG_SOURCES} LIBS throng::navmesh throng::mesh ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/navmesh)
endfunction()

throng_add_navmesh_test(navmesh_slice_tests
  SOURCES navmesh/slice_test.cpp mesh/model_files.cpp
  LIBS TBB::tbb)
target_include_directories(navmesh_slice_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/mesh)
target_compile_definitions(navmesh_slice_tests PRIVATE THRONG_ASSET_BUILDING="${PROJECT_SOURCE_DIR}/assets/building.glb")
throng_add_navmesh_test(navmesh_cdt_tests
  SOURCES navmesh/navigable_area_test.cpp navmesh/refine_bottlenecks_test.cpp)
throng_add_navmesh_test(navmesh_cells_tests
  SOURCES navmesh/cells_test.cpp)
throng_add_navmesh_test(navmesh_tree_tests
  SOURCES navmesh/topology_test.cpp navmesh/abstraction_test.cpp navmesh/roadmap_test.cpp)
throng_add_navmesh_test(navmesh_file_tests
  SOURCES navmesh/navmesh_file_test.cpp)
throng_add_navmesh_test(navmesh_measure_tests
  SOURCES navmesh/measure_test.cpp)
throng_add_test(navmesh_pipeline_tests unit
  SOURCES navmesh/pipeline_test.cpp
  LIBS throng::navmesh)
add_dependencies(navmesh_pipeline_tests throng-assets)
target_compile_definitions(navmesh_pipeline_tests PRIVATE THRONG_ASSET_BUILDING="${PROJECT_SOURCE_DIR}/assets/building.glb")

# Planning: each test target compiles the planning sources it needs, so
# they can be worked on in isolation; models are baked once per program.
set(PLANNING_SRC ${PROJECT_SOURCE_DIR}/libs/planning/src)
function(throng_add_planning_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;UNITS" ${ARGN})
  set(units)
  foreach(unit ${ARG_UNITS})
    list(APPEND units ${PLANNING_SRC}/${unit}.cpp)
  endforeach()
  throng_add_test(${name} unit SOURCES ${ARG_SOURCES} planning/baked_models.cpp ${units} LIBS throng::navmesh)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/libs/planning/include ${PLANNING_SRC}
                                             ${CMAKE_CURRENT_SOURCE_DIR}/planning)
  add_dependencies(${name} throng-assets)
endfunction()
throng_add_planning_test(planning_locator_tests SOURCES planning/cell_locator_test.cpp UNITS cell_locator)
throng_add_planning_test(planning_astar_tests
  SOURCES planning/flat_astar_test.cpp planning/hierarchical_astar_test.cpp
  UNITS flat_astar hierarchical_astar)
throng_add_planning_test(planning_corridor_tests SOURCES planning/corridor_test.cpp UNITS corridor)
throng_add_planning_test(planning_goal_field_tests SOURCES planning/goal_field_test.cpp UNITS goal_field flat_astar)

# ClearPath's tests check its private velocity-space geometry directly.
target_include_directories(crowd_clearpath_tests PRIVATE ${PROJECT_SOURCE_DIR}/libs/crowd/src)
# P-ClearPath's tests drive the batch driver and the SIMD kernel directly.
target_include_directories(crowd_pclearpath_tests PRIVATE ${PROJECT_SOURCE_DIR}/libs/crowd/src)
