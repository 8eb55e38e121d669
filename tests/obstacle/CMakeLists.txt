add_executable(engrais_obstacle_tests corridor_test.cpp drive_guard_test.cpp)
target_link_libraries(engrais_obstacle_tests PRIVATE engrais::obstacle engrais::navigation
  GTest::gtest_main engrais_warnings)
gtest_discover_tests(engrais_obstacle_tests DISCOVERY_TIMEOUT 60)
