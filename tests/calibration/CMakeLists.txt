add_executable(engrais_calibration_tests mount_calibration_test.cpp)
target_link_libraries(engrais_calibration_tests PRIVATE engrais::calibration GTest::gtest_main
  engrais_warnings)
gtest_discover_tests(engrais_calibration_tests DISCOVERY_TIMEOUT 60)

# The row selector's online mount check (navigation/fusion_consistency.hpp).
add_executable(engrais_mount_check_tests mount_check_test.cpp)
target_link_libraries(engrais_mount_check_tests PRIVATE engrais::navigation GTest::gtest_main
  engrais_warnings)
gtest_discover_tests(engrais_mount_check_tests DISCOVERY_TIMEOUT 60)

# Calibrate on one simulated field, drive another with the result.
add_executable(engrais_calibration_closed_loop_tests calibration_closed_loop_test.cpp)
target_link_libraries(engrais_calibration_closed_loop_tests PRIVATE engrais_experiments
  engrais_components engrais_drivers engrais::findlines GTest::gtest_main engrais_warnings)
target_compile_definitions(engrais_calibration_closed_loop_tests PRIVATE
  ENGRAIS_LAUNCH_CFG_DIR="${PROJECT_SOURCE_DIR}/launch_cfg")
gtest_discover_tests(engrais_calibration_closed_loop_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120 LABELS closed_loop)

# engrais-calibrate and the overlays on the command line: bad input and a drive that gave too
# little are exit code 2 with the reason.
set(expect_exit ${PROJECT_SOURCE_DIR}/tests/support/expect_exit.sh)
set(calibration_dir ${CMAKE_CURRENT_BINARY_DIR}/calibration_cli)
file(MAKE_DIRECTORY ${calibration_dir})
file(WRITE ${calibration_dir}/not_mcap.mcap "this is not a recording\n")
file(WRITE ${calibration_dir}/bad_overlay.yaml "components:\n  nobody:\n    parameters: {x: 1}\n")
add_test(NAME engrais_calibrate_no_source
         COMMAND sh ${expect_exit} 2 "either --recording" $<TARGET_FILE:engrais-calibrate>)
add_test(NAME engrais_calibrate_damaged_recording
         COMMAND sh ${expect_exit} 2 "not_mcap.mcap" $<TARGET_FILE:engrais-calibrate>
                 --recording ${calibration_dir}/not_mcap.mcap)
add_test(NAME engrais_sim_overlay_unknown_component
         COMMAND sh ${expect_exit} 2 "bad_overlay.yaml:2:3: the graph .* has no component 'nobody'"
                 $<TARGET_FILE:engrais-sim> --overlay ${calibration_dir}/bad_overlay.yaml
                 --out ${calibration_dir}/x)
# 20 s of driving: the first lane's first metres only.
add_test(NAME engrais_calibrate_short_drive_recording
         COMMAND $<TARGET_FILE:engrais-sim> --field engrais1 --max-time 20 --out
                 ${calibration_dir}/short --record ${calibration_dir}/short.mcap)
add_test(NAME engrais_calibrate_refuses_a_short_drive
         COMMAND sh ${expect_exit} 2 "no calibration: too short: [0-9.]+ m driven along rows"
                 $<TARGET_FILE:engrais-calibrate> --recording ${calibration_dir}/short.mcap)
# The mount check replayed: 20 s give less than its 10 m of shared rows, so it never becomes
# valid and says so; it writes no overlay.
add_test(NAME engrais_calibrate_check_mounts_short_drive
         COMMAND sh ${expect_exit} 0 "never valid: too little driven along rows both lidars saw"
                 $<TARGET_FILE:engrais-calibrate> --recording ${calibration_dir}/short.mcap
                 --check-mounts)
add_test(NAME engrais_calibrate_check_mounts_writes_no_overlay
         COMMAND sh ${expect_exit} 2 "--check-mounts replays a --recording"
                 $<TARGET_FILE:engrais-calibrate> --recording ${calibration_dir}/short.mcap
                 --check-mounts --overlay ${calibration_dir}/never.yaml)
set_tests_properties(engrais_calibrate_short_drive_recording PROPERTIES
                     FIXTURES_SETUP calibration_short_drive)
set_tests_properties(engrais_calibrate_refuses_a_short_drive
                     engrais_calibrate_check_mounts_short_drive
                     engrais_calibrate_check_mounts_writes_no_overlay PROPERTIES
                     FIXTURES_REQUIRED calibration_short_drive)
set_tests_properties(engrais_calibrate_no_source engrais_calibrate_damaged_recording
                     engrais_sim_overlay_unknown_component engrais_calibrate_short_drive_recording
                     engrais_calibrate_refuses_a_short_drive engrais_calibrate_check_mounts_short_drive
                     engrais_calibrate_check_mounts_writes_no_overlay PROPERTIES
                     LABELS graphs TIMEOUT 60)

# The mount check in the row selector component, on a bus.
add_executable(engrais_mount_check_component_tests mount_check_component_test.cpp)
target_include_directories(engrais_mount_check_component_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/drivers)
target_link_libraries(engrais_mount_check_component_tests PRIVATE engrais_components
  engrais::composition yaml-cpp GTest::gtest_main engrais_warnings)
gtest_discover_tests(engrais_mount_check_component_tests DISCOVERY_TIMEOUT 60)
