add_executable(engrais_navigation_tests
  closed_loop_test.cpp
  control_cycle_test.cpp
  control_inputs_test.cpp
  fsm_test.cpp
  fusion_test.cpp
  lane_estimator_test.cpp
  odometry_test.cpp
  row_direction_memory_test.cpp
  row_direction_test.cpp
  fuzzy_controller_test.cpp
  navigator_test.cpp
  selector_test.cpp)
target_link_libraries(engrais_navigation_tests PRIVATE engrais::navigation GTest::gtest_main
  engrais_warnings)
target_compile_definitions(engrais_navigation_tests PRIVATE
  ENGRAIS_LAUNCH_CFG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../launch_cfg"
  ENGRAIS_NAV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(engrais_navigation_tests DISCOVERY_TIMEOUT 60)

# The navigation components (row selector, fuzzy controller, row FSM) on a bus with the virtual
# executor, built by the registry as a graph would build them.
add_executable(engrais_navigation_components_tests navigation_components_test.cpp
  lidar_frames_test.cpp)
# The drivers' component rig and the composition tests' error_of helper.
target_include_directories(engrais_navigation_components_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/drivers ${PROJECT_SOURCE_DIR}/tests/composition)
target_link_libraries(engrais_navigation_components_tests PRIVATE engrais_components
  engrais::composition yaml-cpp GTest::gtest_main engrais_warnings)
target_compile_definitions(engrais_navigation_components_tests PRIVATE
  ENGRAIS_LAUNCH_CFG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../launch_cfg")
gtest_discover_tests(engrais_navigation_components_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# engrais::RowFsm's guards: heartbeat, e-stop, drive mode, battery, one lidar lost.
add_executable(engrais_row_fsm_guards_tests row_fsm_guards_test.cpp)
target_include_directories(engrais_row_fsm_guards_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/drivers)
target_link_libraries(engrais_row_fsm_guards_tests PRIVATE engrais_components
  engrais::composition yaml-cpp GTest::gtest_main engrais_warnings)
target_compile_definitions(engrais_row_fsm_guards_tests PRIVATE
  ENGRAIS_LAUNCH_CFG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../launch_cfg")
gtest_discover_tests(engrais_row_fsm_guards_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# The navigation messages' state and status values against their names, and a state name given as
# a parameter (the simulation referee's end_states).
add_executable(engrais_navigation_values_tests navigation_values_test.cpp)
target_include_directories(engrais_navigation_values_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/drivers ${PROJECT_SOURCE_DIR}/tests/composition)
target_link_libraries(engrais_navigation_values_tests PRIVATE engrais_components engrais_drivers
  engrais::composition yaml-cpp GTest::gtest_main engrais_warnings)
gtest_discover_tests(engrais_navigation_values_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
