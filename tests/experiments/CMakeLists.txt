# engrais-bench: argument parsing, statistics, the report writer on synthetic runs, and one tiny
# real grid through the engrais-bench binary. The experiments libraries are OBJECT libraries, so
# the component registrations reach the test binary.
add_executable(engrais_experiments_tests
  bench_options_test.cpp
  bench_stats_test.cpp
  bench_report_test.cpp
  bench_grid_test.cpp
  start_pose_test.cpp
  stress_suite_test.cpp)
target_link_libraries(engrais_experiments_tests PRIVATE engrais_experiments_bench
  engrais_experiments engrais_components engrais_drivers engrais::findlines engrais::sim
  GTest::gtest_main engrais_warnings)
target_compile_definitions(engrais_experiments_tests PRIVATE
  ENGRAIS_BENCH_BIN="$<TARGET_FILE:engrais-bench>")
add_dependencies(engrais_experiments_tests engrais-bench)
gtest_discover_tests(engrais_experiments_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
