add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE engrais::sim engrais_warnings benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE
  ENGRAIS_FIELDS_DIR="${ENGRAIS_SOURCE_DIR}/launch_cfg/fields")
