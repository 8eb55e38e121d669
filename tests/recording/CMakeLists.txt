# MCAP recording and replay: the file format alone, a simulated run replayed through findlines,
# the command-line front ends, and the recording read by the reference Node libraries.
add_executable(engrais_recording_tests mcap_file_test.cpp replay_test.cpp ros2_definitions_test.cpp)
target_link_libraries(engrais_recording_tests PRIVATE engrais::recording engrais_components
  engrais_drivers GTest::gtest_main engrais_warnings)
target_compile_definitions(engrais_recording_tests PRIVATE ENGRAIS_SOURCE_TREE="${ENGRAIS_SOURCE_DIR}")
gtest_discover_tests(engrais_recording_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS recording)
# GCC 12 under AddressSanitizer reports the std::function inside libstdc++'s own std::regex states
# as maybe used uninitialized (in <bits/regex_automaton.h>, not in this file); -Werror would make
# that a broken asan build. The release build keeps the warning for this file too.
if(ENGRAIS_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(ros2_definitions_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

# One recorded simulated run (20 s of engrais1) shared by the tests below.
set(rec_dir ${CMAKE_CURRENT_BINARY_DIR}/sim_run)
add_test(NAME recording_sim_run
         COMMAND engrais-sim --field engrais1 --max-time 20 --record ${rec_dir}/sim.mcap --out ${rec_dir})
set_tests_properties(recording_sim_run PROPERTIES FIXTURES_SETUP sim_mcap LABELS recording
                     PASS_REGULAR_EXPRESSION "recorded [0-9]+ messages")

set(expect_2 ${PROJECT_SOURCE_DIR}/tests/support/expect_exit.sh)
add_test(NAME engrais_host_replay_truncated
         COMMAND sh -c "head -c 20000 '${rec_dir}/sim.mcap' > '${rec_dir}/truncated.mcap' && sh '${expect_2}' 2 'truncated' '$<TARGET_FILE:engrais-host>' --graph '${PROJECT_SOURCE_DIR}/launch_cfg/demo.yaml' --replay '${rec_dir}/truncated.mcap'")
add_test(NAME engrais_host_replay_not_mcap
         COMMAND sh ${expect_2} 2 "not an MCAP file" $<TARGET_FILE:engrais-host>
                 --graph ${PROJECT_SOURCE_DIR}/launch_cfg/demo.yaml --replay ${PROJECT_SOURCE_DIR}/launch_cfg/demo.yaml)
add_test(NAME engrais_host_record_unknown_topic
         COMMAND sh ${expect_2} 2 "has no topic '/nowhere'" $<TARGET_FILE:engrais-host>
                 --graph ${PROJECT_SOURCE_DIR}/launch_cfg/demo.yaml --record ${rec_dir}/x.mcap --topics /nowhere)
# Replay of the recorded scans through findlines alone, recorded again: the command line end to end.
add_test(NAME engrais_host_replay_findlines
         COMMAND engrais-host --graph ${CMAKE_CURRENT_SOURCE_DIR}/findlines_replay.yaml
                 --replay ${rec_dir}/sim.mcap --topics /front/scan,/back/scan --record ${rec_dir}/replayed.mcap)
set_tests_properties(engrais_host_replay_truncated engrais_host_replay_findlines PROPERTIES
                     FIXTURES_REQUIRED sim_mcap LABELS recording)

engrais_node_test(node_mcap_recording mcap_recording.test.mjs sim_mcap "ENGRAIS_MCAP=${rec_dir}/sim.mcap")
