add_executable(closed_loop_test closed_loop_test.cpp field_robustness_test.cpp safety_stop_test.cpp
  wheel_status_test.cpp obstacle_stop_test.cpp)
target_link_libraries(closed_loop_test PRIVATE engrais_experiments engrais_components engrais_drivers engrais::findlines
                      GTest::gtest_main engrais_warnings)
target_compile_definitions(closed_loop_test PRIVATE
  ENGRAIS_FIELDS_DIR="${PROJECT_SOURCE_DIR}/launch_cfg/fields"
  ENGRAIS_LAUNCH_CFG_DIR="${PROJECT_SOURCE_DIR}/launch_cfg")
# A closed-loop test simulates minutes of driving as fast as the CPU allows; a sanitizer build
# runs it several times slower (ThreadSanitizer most: the Ruby run below 300 s in release took
# longer than 300 s under it on a loaded 2-core machine), so those builds give it longer.
set(closed_loop_timeout 300)
if(ENGRAIS_SANITIZE)
  set(closed_loop_timeout 1200)
endif()
gtest_discover_tests(closed_loop_test PROPERTIES TIMEOUT ${closed_loop_timeout} LABELS closed_loop)
