# Google Benchmark micro-benchmarks of the kernels (not run by CTest: speed
# is measured, never asserted). Run e.g. build/release/apps/throng/bench/kernels/crowd_bench.
find_package(benchmark REQUIRED)

function(throng_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  throng_set_warnings(${name})
endfunction()

throng_add_benchmark(crowd_bench SOURCES crowd_bench.cpp LIBS throng::crowd)
throng_add_benchmark(delaunay_bench SOURCES delaunay_bench.cpp LIBS throng::crowd)
# The solver benchmarks time ClearPath's private kernels directly.
target_include_directories(crowd_bench PRIVATE ${PROJECT_SOURCE_DIR}/libs/crowd/src)
