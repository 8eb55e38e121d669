# Heartbeat watchdog, command hold and schedules (plain library), and the Heartbeat component.
add_library(engrais_safety STATIC src/watchdog.cpp)
add_library(engrais::safety ALIAS engrais_safety)
target_include_directories(engrais_safety PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_safety PRIVATE engrais_warnings)

add_library(engrais_driver_safety OBJECT heartbeat_component.cpp)
target_link_libraries(engrais_driver_safety PUBLIC engrais::composition engrais::safety
                      engrais_components_support PRIVATE engrais_warnings)
target_link_libraries(engrais_drivers INTERFACE engrais_driver_safety $<TARGET_OBJECTS:engrais_driver_safety>)
