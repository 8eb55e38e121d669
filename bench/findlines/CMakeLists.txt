# The scans of the four paper fields and of a dense field, shared by the findlines benchmarks.
add_library(engrais_bench_scenarios STATIC scenarios.cpp)
target_include_directories(engrais_bench_scenarios PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR} ${ENGRAIS_SOURCE_DIR}/tests/findlines/support)
target_compile_definitions(engrais_bench_scenarios PRIVATE
  ENGRAIS_FIELDS_DIR="${ENGRAIS_SOURCE_DIR}/launch_cfg/fields"
  ENGRAIS_SHARED_FIELDS_DIR="${ENGRAIS_SOURCE_DIR}/../shared/fields")
target_link_libraries(engrais_bench_scenarios PUBLIC engrais::findlines engrais::lidar_filter
  PRIVATE engrais_warnings)
# Render with the simulator's lidar when it is part of the build, else with the test ray-caster.
if(TARGET engrais::sim)
  target_link_libraries(engrais_bench_scenarios PRIVATE engrais::sim)
  target_compile_definitions(engrais_bench_scenarios PRIVATE ENGRAIS_BENCH_USE_SIM=1)
endif()

add_executable(bench_findlines bench_findlines.cpp)
target_link_libraries(bench_findlines PRIVATE
  engrais_bench_scenarios benchmark::benchmark engrais_warnings)

# The neighbourhood's sweep against PCL's kd-tree on the same scans (neighbourhood.hpp says why
# the sweep stays).
if(ENGRAIS_HAVE_PCL)
  add_executable(bench_neighbourhood bench_neighbourhood.cpp)
  target_link_libraries(bench_neighbourhood PRIVATE
    engrais_bench_scenarios benchmark::benchmark pcl_common pcl_kdtree engrais_warnings)
endif()
