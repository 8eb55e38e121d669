# Real-robot drivers: codecs and safety logic alone, and the components end to end against fakes
# (a simulated Ez-Wheel behind a pseudo-terminal, a SICK replay server on 127.0.0.1).
add_executable(engrais_drivers_tests
  ezwheel_protocol_test.cpp
  wheel_link_test.cpp
  safety_test.cpp
  sick_cola_b_test.cpp
  sick_stale_scan_test.cpp
  sick_tim_component_test.cpp
  motor_bridge_component_test.cpp
  teleop_test.cpp
  teleop_component_test.cpp
  robot_graph_test.cpp)
target_include_directories(engrais_drivers_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(engrais_drivers_tests PRIVATE
  engrais::ezwheel engrais::safety engrais::sick_tim engrais::teleop
  engrais_driver_ezwheel engrais_driver_safety engrais_driver_sick_tim engrais_driver_teleop
  engrais::composition yaml-cpp GTest::gtest_main engrais_warnings)
target_compile_definitions(engrais_drivers_tests PRIVATE
  ENGRAIS_DRIVERS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ENGRAIS_ROBOT_GRAPH="${ENGRAIS_SOURCE_DIR}/launch_cfg/robot.yaml")
gtest_discover_tests(engrais_drivers_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# The capture's DIST1 figures, derived by a decoder that shares no code with the driver; the same
# figures are asserted by ColaB.TheCaptureHoldsSixteenValidScanFrames and listed in data/README.md.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME sick_capture_counts_by_independent_decoder
           COMMAND sh ${PROJECT_SOURCE_DIR}/tests/support/expect_exit.sh 0
                   "telegrams 16, DIST1 values 12976, invalid \\(<= 2\\) 178, valid min 138 mm, valid max 2909 mm"
                   ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/data/count_dist1.py)
  set_tests_properties(sick_capture_counts_by_independent_decoder PROPERTIES TIMEOUT 60)
endif()
