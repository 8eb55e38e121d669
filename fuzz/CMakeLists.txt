# libFuzzer targets (the `fuzz` preset: clang-14, -fsanitize=fuzzer plus ASan and UBSan). Each one
# also checks a property (see the sources); scripts/fuzz.sh [SECONDS] builds and runs them all,
# and CTest runs each for a few seconds on its committed corpus (fuzz/corpus/<name>).
set(ENGRAIS_FUZZ_SECONDS 5 CACHE STRING "seconds per fuzz target under CTest")
add_custom_target(engrais_fuzz)

function(engrais_fuzz_target name)
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} engrais_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(engrais_fuzz fuzz_${name})
  # A scratch corpus in the build folder, seeded from the committed one, which stays as it is.
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   sh -c "mkdir -p '${work}' && exec \"$0\" -max_total_time=${ENGRAIS_FUZZ_SECONDS} -print_final_stats=1 '${work}' '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}'"
                   $<TARGET_FILE:fuzz_${name}>)
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

engrais_fuzz_target(cola_b engrais::sick_tim)
engrais_fuzz_target(ezwheel engrais::ezwheel)
engrais_fuzz_target(graph engrais::composition)
engrais_fuzz_target(field_csv engrais::sim)
