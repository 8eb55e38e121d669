add_executable(engrais_sim_tests
  field_test.cpp
  generator_test.cpp
  lidar_test.cpp
  robot_test.cpp
  scoring_test.cpp
  outputs_test.cpp
  csv_bom_test.cpp
  curved_field_test.cpp
  family_test.cpp
  realism_test.cpp
  obstacles_test.cpp
  shared_field_test.cpp
)
target_link_libraries(engrais_sim_tests PRIVATE engrais::sim engrais_warnings GTest::gtest_main)
target_compile_definitions(engrais_sim_tests PRIVATE
  ENGRAIS_FIELDS_DIR="${ENGRAIS_SOURCE_DIR}/launch_cfg/fields")
gtest_discover_tests(engrais_sim_tests DISCOVERY_TIMEOUT 60)
