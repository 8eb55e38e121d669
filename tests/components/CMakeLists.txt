# The components' parameter schemas, built by the registry as a graph builds them.
add_executable(engrais_component_parameters_tests parameter_schemas_test.cpp)
target_include_directories(engrais_component_parameters_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/drivers ${PROJECT_SOURCE_DIR}/tests/composition)
target_link_libraries(engrais_component_parameters_tests PRIVATE engrais_components engrais_drivers
  engrais::composition yaml-cpp GTest::gtest_main engrais_warnings)
gtest_discover_tests(engrais_component_parameters_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# engrais-host --describe: an unknown type is bad input naming it.
add_test(NAME describe_unknown_type_exits_2
         COMMAND sh ${PROJECT_SOURCE_DIR}/tests/support/expect_exit.sh 2
                 "unknown component type 'engrais::Nope'"
                 $<TARGET_FILE:engrais-host> --describe engrais::Nope)
# docs/parameters.md is engrais-host --describe-all --markdown; it may never go stale.
add_test(NAME parameter_reference_is_current
         COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/gen-parameters.sh --check
                 $<TARGET_FILE:engrais-host>)
# Every component type engrais-host registers has a parameter table: --describe-all names none
# as not described.
add_test(NAME every_component_type_is_described
         COMMAND $<TARGET_FILE:engrais-host> --describe-all)
set_tests_properties(every_component_type_is_described PROPERTIES
                     FAIL_REGULAR_EXPRESSION "not described")
