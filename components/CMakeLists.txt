# Conversions between messages and the algorithms' plain types, shared by components and drivers.
add_library(engrais_components_support INTERFACE)
target_include_directories(engrais_components_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_components_support INTERFACE engrais::composition engrais::geometry)

# Thin adapters between algorithms and topics. An OBJECT library, so that every registration
# object reaches the executables that link it (a static archive would let the linker drop them).
add_library(engrais_components OBJECT
  demo_counter.cpp
  demo_checker.cpp
  lidar_filter_component.cpp
  lidar_frames.cpp
  findlines_component.cpp
  row_selector_component.cpp
  fuzzy_controller_component.cpp
  row_fsm_component.cpp
  mount_calibration_component.cpp
  obstacle_detector_component.cpp
  status_monitor_component.cpp)
target_link_libraries(engrais_components
  PUBLIC engrais_components_support engrais::lidar_filter engrais::findlines engrais::navigation
         engrais::calibration engrais::obstacle engrais::safety
  PRIVATE engrais_warnings)
