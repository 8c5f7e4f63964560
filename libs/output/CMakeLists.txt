# What a run leaves on disk: trajectories (binary, CSV, JuPedSim SQLite),
# the time series and summary.json, written by observers of the runtime.
throng_add_library(output
  src/trajectory_file.cpp
  src/trajectory_csv.cpp
  src/trajectory_sqlite.cpp
  src/run_recorder.cpp)
target_link_libraries(throng_output PUBLIC throng::core throng::runtime
                                    PRIVATE SQLite::SQLite3 TBB::tbb nlohmann_json::nlohmann_json)
