# Teleoperation: mappers and device access (plain library), PS4/keyboard components and the mixer.
add_library(engrais_teleop STATIC src/teleop_mapper.cpp src/devices.cpp)
add_library(engrais::teleop ALIAS engrais_teleop)
target_include_directories(engrais_teleop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_teleop PRIVATE engrais_warnings)

add_library(engrais_driver_teleop OBJECT
  ps4_teleop_component.cpp
  keyboard_teleop_component.cpp
  teleop_mixer_component.cpp)
target_link_libraries(engrais_driver_teleop PUBLIC engrais::composition engrais::teleop
                      engrais_components_support PRIVATE engrais_warnings)
target_link_libraries(engrais_drivers INTERFACE engrais_driver_teleop $<TARGET_OBJECTS:engrais_driver_teleop>)
