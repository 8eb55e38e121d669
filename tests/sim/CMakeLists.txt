add_executable(engrais_sim_tests
  test_field.cpp
  test_generator.cpp
  test_lidar.cpp
  test_robot.cpp
  test_scoring.cpp
  test_outputs.cpp
  test_csv_bom.cpp
  test_curved_field.cpp
  test_family.cpp
  test_realism.cpp
  test_obstacles.cpp
)
target_link_libraries(engrais_sim_tests PRIVATE engrais::sim engrais_warnings GTest::gtest_main)
target_compile_definitions(engrais_sim_tests PRIVATE
  ENGRAIS_FIELDS_DIR="${ENGRAIS_SOURCE_DIR}/launch_cfg/fields")
gtest_discover_tests(engrais_sim_tests DISCOVERY_TIMEOUT 60)
