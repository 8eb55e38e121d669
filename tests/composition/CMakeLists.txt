# Unit tests of the composition core. engrais_components is an OBJECT library, so the demo
# components' registrations reach the test binary.
add_executable(engrais_composition_tests
  test_components.cpp
  bus_test.cpp
  executor_test.cpp
  parameters_test.cpp
  parameter_table_test.cpp
  graph_test.cpp
  graph_overlay_test.cpp
  graph_include_test.cpp
  graph_namespace_test.cpp
  graph_robot_test.cpp
  clock_offset_test.cpp
  data_path_test.cpp
  bad_input_test.cpp
  dds_loopback_test.cpp)
target_link_libraries(engrais_composition_tests PRIVATE engrais::composition engrais_components
  GTest::gtest_main engrais_warnings)
target_compile_definitions(engrais_composition_tests PRIVATE
  ENGRAIS_DEMO_GRAPH="${ENGRAIS_SOURCE_DIR}/launch_cfg/demo.yaml"
  ENGRAIS_SOURCE_TREE="${ENGRAIS_SOURCE_DIR}")
gtest_discover_tests(engrais_composition_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# End-to-end: the engrais-host binary on the demo graph, in one process and split over Fast DDS.
find_program(ENGRAIS_FAST_DISCOVERY_SERVER fast-discovery-server)
add_executable(engrais_composition_integration_tests integration_test.cpp)
target_link_libraries(engrais_composition_integration_tests PRIVATE GTest::gtest_main
  engrais_warnings)
target_compile_definitions(engrais_composition_integration_tests PRIVATE
  ENGRAIS_HOST_BIN="$<TARGET_FILE:engrais-host>"
  ENGRAIS_DEMO_GRAPH="${ENGRAIS_SOURCE_DIR}/launch_cfg/demo.yaml"
  ENGRAIS_DISCOVERY_SERVER_BIN="${ENGRAIS_FAST_DISCOVERY_SERVER}")
add_dependencies(engrais_composition_integration_tests engrais-host)
set(integration_env "")
if(ENGRAIS_SANITIZE MATCHES "thread")
  # The engrais-host children inherit this; see tsan.supp for why Fast DDS needs suppressions.
  set(integration_env
      "TSAN_OPTIONS=halt_on_error=1 suppressions=${ENGRAIS_SOURCE_DIR}/tests/tsan.supp")
elseif(ENGRAIS_SANITIZE MATCHES "address")
  # libfastrtps 2.9.1 itself frees an object with the wrong size when a DataReader is deleted
  # (RTPSReader::~RTPSReader, 64 bytes allocated, 56 freed); that one check is off for the
  # engrais-host children only. The unit tests, which create no DDS entity, keep it.
  set(integration_env "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0")
endif()
gtest_discover_tests(engrais_composition_integration_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 60 LABELS integration ENVIRONMENT "${integration_env}")

# The navigation graph split as on the robot (launch_cfg/sim_split.yaml), one process per host, in
# network namespaces of its own when run as root with `ip` (else on loopback); then the same with
# two boards' clocks 2 s off (libfaketime). About a minute of real driving each.
if(ENGRAIS_FAST_DISCOVERY_SERVER)
  foreach(variant plain skew)
    add_test(NAME split_navigation_${variant}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/split_navigation.sh $<TARGET_FILE:engrais-host>
                     ${ENGRAIS_FAST_DISCOVERY_SERVER} ${ENGRAIS_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/split_navigation_${variant} auto ${variant})
    set_tests_properties(split_navigation_${variant} PROPERTIES LABELS "integration;split"
                         TIMEOUT 180 SKIP_RETURN_CODE 77)
  endforeach()
  # Central's link cut for 5 s in the first lane (network namespaces only, else skipped): the
  # wheels stop and the mission goes on by itself to the lane's end. About 30 s.
  add_test(NAME split_navigation_outage
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/split_navigation.sh $<TARGET_FILE:engrais-host>
                   ${ENGRAIS_FAST_DISCOVERY_SERVER} ${ENGRAIS_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/split_navigation_outage auto outage=5)
  set_tests_properties(split_navigation_outage PROPERTIES LABELS "integration;split"
                       TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()

# DDS-Security on the split demo (scripts/make-security.sh into the test's folder): secured hosts
# exchange every count, an unsecured reader or writer none, and hosts without the permission for a
# topic cannot create its endpoints. About 15 s.
find_program(ENGRAIS_OPENSSL openssl)
if(ENGRAIS_OPENSSL)
  add_test(NAME dds_security
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh $<TARGET_FILE:engrais-host>
                   ${ENGRAIS_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/dds_security)
  set_tests_properties(dds_security PROPERTIES LABELS integration TIMEOUT 90)
  # A secured host with a discovery server is refused (exit 2); secured hosts in network
  # namespaces find each other by the graph's discovery_peers and not without. About 15 s.
  add_test(NAME dds_security_peers
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security_peers_test.sh
                   $<TARGET_FILE:engrais-host> ${ENGRAIS_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/dds_security_peers)
  set_tests_properties(dds_security_peers PROPERTIES LABELS integration TIMEOUT 90
                       SKIP_RETURN_CODE 77)
endif()

# engrais-launch on the demo graph: bad input, prefixed output, every host stopped on SIGTERM.
add_test(NAME engrais_launch
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch_test.sh
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/engrais-launch ${ENGRAIS_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/engrais_launch)
set_tests_properties(engrais_launch PROPERTIES LABELS integration TIMEOUT 90)

# Fast DDS 2.9 (Debian's libfastrtps) frees its statistics reader with a size other than the one it
# allocated, in its own code when a participant is deleted, which AddressSanitizer's
# new-delete-type-mismatch check aborts on. The engrais-host processes these scripts start are
# allowed it; every other check stays on, and the gtest suites keep this one too.
if(ENGRAIS_SANITIZE MATCHES "address")
  foreach(t split_navigation_plain split_navigation_skew split_navigation_outage dds_security engrais_launch)
    if(TEST ${t})
      set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT_MODIFICATION
                   "ASAN_OPTIONS=string_append::new_delete_type_mismatch=0")
    endif()
  endforeach()
  # The skewed clocks come from libfaketime, preloaded ahead of the ASan runtime, which ASan then
  # refuses at start unless told not to check the order.
  if(TEST split_navigation_skew)
    set_property(TEST split_navigation_skew APPEND PROPERTY ENVIRONMENT_MODIFICATION
                 "ASAN_OPTIONS=string_append::verify_asan_link_order=0")
  endif()
endif()
