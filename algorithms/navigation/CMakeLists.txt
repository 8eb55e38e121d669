add_library(engrais_navigation
  src/control_cycle.cpp
  src/control_inputs.cpp
  src/drive_guard.cpp
  src/fsm.cpp
  src/fusion.cpp
  src/fusion_consistency.cpp
  src/fuzzy_controller.cpp
  src/lane_estimator.cpp
  src/lane_guidance.cpp
  src/navigator.cpp
  src/odometry.cpp
  src/path_clearance.cpp
  src/row_direction.cpp
  src/row_direction_memory.cpp
  src/row_tracker.cpp
  src/selector.cpp
  src/types.cpp)
add_library(engrais::navigation ALIAS engrais_navigation)
target_include_directories(engrais_navigation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_navigation
  PUBLIC engrais::geometry engrais::obstacle
  PRIVATE PkgConfig::FUZZYLITE engrais_warnings)
