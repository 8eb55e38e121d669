# The live view watched by the Foxglove WebSocket client library (Node), on loopback only.
engrais_node_test(node_foxglove_live foxglove_live.test.mjs ""
                  "ENGRAIS_SIM=$<TARGET_FILE:engrais-sim>" "ENGRAIS_OUT=${CMAKE_CURRENT_BINARY_DIR}/live")
set_tests_properties(node_foxglove_live PROPERTIES RUN_SERIAL ON)
