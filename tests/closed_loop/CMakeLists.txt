add_executable(closed_loop_test closed_loop_test.cpp field_robustness_test.cpp safety_stop_test.cpp
  wheel_status_test.cpp obstacle_stop_test.cpp)
target_link_libraries(closed_loop_test PRIVATE engrais_experiments engrais_components engrais_drivers engrais::findlines
                      GTest::gtest_main engrais_warnings)
target_compile_definitions(closed_loop_test PRIVATE
  ENGRAIS_FIELDS_DIR="${PROJECT_SOURCE_DIR}/launch_cfg/fields"
  ENGRAIS_LAUNCH_CFG_DIR="${PROJECT_SOURCE_DIR}/launch_cfg")
gtest_discover_tests(closed_loop_test PROPERTIES TIMEOUT 300 LABELS closed_loop)
