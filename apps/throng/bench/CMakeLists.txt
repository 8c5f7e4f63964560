# Every benchmark of Throng:
# - here, the `throng bench` suites (bake, path, avoid, scenes, render),
#   compiled into the throng program;
# - baselines/, the Recast and Detour programs that `throng bench bake` and
#   `throng bench path` run beside Throng's bake and planner;
# - kernels/, Google Benchmark micro-benchmarks of the crowd kernels.
target_sources(throng PRIVATE
  bench_command.cpp
  bench_path.cpp
  bench_avoid.cpp
  bench_scenes.cpp
  bench_render.cpp)

add_subdirectory(baselines)

if(THRONG_BUILD_BENCHMARKS)
  add_subdirectory(kernels)
endif()
