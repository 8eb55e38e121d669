# Front ends that compose the simulation graph and read its results: engrais-sim (one run) and
# engrais-bench (the paper's results table over many runs).
# OBJECT libraries throughout, so the component registrations always reach the programs.
add_library(engrais_experiments OBJECT src/sim_run.cpp src/start_pose.cpp src/graph_overlay.cpp)
target_include_directories(engrais_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_experiments
  PUBLIC engrais::composition engrais::sim engrais::navigation engrais::statistics
  engrais_components_support
  engrais_driver_simulated_field
  PRIVATE engrais_warnings)

find_package(CLI11 REQUIRED)
add_executable(engrais-sim app/engrais_sim.cpp)
target_link_libraries(engrais-sim PRIVATE engrais_experiments engrais::recording engrais_components engrais_drivers engrais::findlines CLI11::CLI11 engrais_warnings)

# engrais-bench: the grid of runs, statistics, the paper's reference figures and the report.
add_library(engrais_experiments_bench OBJECT
  src/bench_options.cpp src/bench_stats.cpp src/bench_paper.cpp src/bench_grid.cpp
  src/bench_progress.cpp src/bench_report.cpp src/stress_report.cpp)
target_include_directories(engrais_experiments_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_experiments_bench
  PUBLIC engrais_experiments engrais::findlines CLI11::CLI11 Threads::Threads
  PRIVATE engrais_warnings)

add_executable(engrais-bench app/engrais_bench.cpp)
target_link_libraries(engrais-bench PRIVATE engrais_experiments_bench engrais_experiments
  engrais_components engrais_drivers engrais::findlines CLI11::CLI11 engrais_warnings)

# engrais-calibrate: the lidars' mounts from a recorded or live drive, as a graph overlay.
add_executable(engrais-calibrate app/engrais_calibrate.cpp)
target_link_libraries(engrais-calibrate PRIVATE engrais_experiments engrais::recording
  engrais_components engrais_drivers engrais::findlines CLI11::CLI11 engrais_warnings)
