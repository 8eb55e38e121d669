add_executable(bench_findlines bench_findlines.cpp scenarios.cpp pcl_baseline.cpp)
target_include_directories(bench_findlines PRIVATE
  ${ENGRAIS_SOURCE_DIR}/tests/findlines/support ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_findlines PRIVATE
  ENGRAIS_FIELDS_DIR="${ENGRAIS_SOURCE_DIR}/launch_cfg/fields"
  ENGRAIS_SHARED_FIELDS_DIR="${ENGRAIS_SOURCE_DIR}/../shared/fields")
target_link_libraries(bench_findlines PRIVATE
  engrais::findlines engrais::lidar_filter benchmark::benchmark ${PCL_LIBRARIES} engrais_warnings)
# Render with the simulator's lidar when it is part of the build, else with the test ray-caster.
if(TARGET engrais::sim)
  target_link_libraries(bench_findlines PRIVATE engrais::sim)
  target_compile_definitions(bench_findlines PRIVATE ENGRAIS_BENCH_USE_SIM=1)
endif()
