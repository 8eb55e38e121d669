# engrais_node_test(NAME FILE FIXTURE ENV...): a CTest test that runs tests/node/FILE with Node's
# own test runner against the npm client libraries that scripts/install-deps.sh installs from
# tests/node/package-lock.json. Skipped, with a message, when node is not installed; failing, with
# the command to run, when node is there but the libraries are not.
set(ENGRAIS_NODE_TEST_RUNNER ${PROJECT_SOURCE_DIR}/tests/node/run_node_test.sh)
function(engrais_node_test name file fixture)
  add_test(NAME ${name} COMMAND sh ${ENGRAIS_NODE_TEST_RUNNER} ${file})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS node TIMEOUT 120
                       ENVIRONMENT "${ARGN}")
  if(fixture)
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${fixture})
  endif()
endfunction()
