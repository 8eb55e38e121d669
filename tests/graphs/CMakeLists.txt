# Every shipped graph builds all its components on every host (engrais-host --check), and the
# command-line front ends answer bad input with exit code 2 and a message.
set(expect_exit ${PROJECT_SOURCE_DIR}/tests/support/expect_exit.sh)
foreach(graph demo sim sim_split robot robot_secure)
  add_test(NAME graph_check_${graph}
           COMMAND sh ${expect_exit} 0 "OK, [0-9]+ components" $<TARGET_FILE:engrais-host>
                   --graph ${PROJECT_SOURCE_DIR}/launch_cfg/${graph}.yaml --check)
  set_tests_properties(graph_check_${graph} PROPERTIES LABELS graphs)
endforeach()

set(expect_2 sh ${expect_exit} 2)
add_test(NAME engrais_sim_unknown_field COMMAND ${expect_2} "neither a field name" $<TARGET_FILE:engrais-sim> --field nowhere --out ${CMAKE_CURRENT_BINARY_DIR}/x)
add_test(NAME engrais_sim_unknown_algorithm COMMAND ${expect_2} "unknown algorithm" $<TARGET_FILE:engrais-sim> --algorithm magic --out ${CMAKE_CURRENT_BINARY_DIR}/x)
add_test(NAME engrais_sim_bad_start COMMAND ${expect_2} "expected X,Y,YAW" $<TARGET_FILE:engrais-sim> --start 1,2 --out ${CMAKE_CURRENT_BINARY_DIR}/x)
add_test(NAME engrais_sim_unknown_profile COMMAND ${expect_2} "noisy not in" $<TARGET_FILE:engrais-sim> --profile noisy --out ${CMAKE_CURRENT_BINARY_DIR}/x)
add_test(NAME engrais_sim_missing_out COMMAND ${expect_2} "out" $<TARGET_FILE:engrais-sim>)
add_test(NAME engrais_host_unknown_component_type COMMAND ${expect_2} "unknown component type 'engrais::Nope'" $<TARGET_FILE:engrais-host> --graph ${CMAKE_CURRENT_SOURCE_DIR}/bad_unknown_type.yaml --check)
set_tests_properties(engrais_sim_unknown_field engrais_sim_unknown_algorithm engrais_sim_bad_start engrais_sim_unknown_profile engrais_sim_missing_out
                     engrais_host_unknown_component_type PROPERTIES LABELS graphs TIMEOUT 60)

# cmake --install to a scratch prefix, and the installed programs find their launch_cfg/ there.
add_test(NAME installed_layout
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/installed_layout.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/installed)
# The script stops at the first failing step (set -e): its exit code decides.
set_tests_properties(installed_layout PROPERTIES LABELS graphs TIMEOUT 120)

add_executable(engrais_graph_tests shared_navigation_test.cpp resolved_topics_test.cpp)
# The component types (their registrations) fill the graphs' robot values.
target_link_libraries(engrais_graph_tests PRIVATE engrais::composition engrais_components
                      engrais_drivers GTest::gtest_main engrais_warnings)
target_compile_definitions(engrais_graph_tests PRIVATE
  ENGRAIS_LAUNCH_CFG_DIR="${PROJECT_SOURCE_DIR}/launch_cfg"
  ENGRAIS_RESOLVED_TOPICS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/resolved_topics")
gtest_discover_tests(engrais_graph_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS graphs)
include(${CMAKE_CURRENT_SOURCE_DIR}/bad_input_exit_codes.cmake)

# engrais-host --status: the simulation graph's components report on /diagnostics and the table
# shows them (4 s of simulated time).
add_test(NAME engrais_host_status_table
         COMMAND sh ${expect_exit} 0 "OK +[0-9.]+ s  obstacles: front lidar: [0-9.]+ Hz; corridor clear"
                 $<TARGET_FILE:engrais-host> --graph ${PROJECT_SOURCE_DIR}/launch_cfg/sim.yaml
                 --status --duration 4)
set_tests_properties(engrais_host_status_table PROPERTIES LABELS graphs TIMEOUT 60)
