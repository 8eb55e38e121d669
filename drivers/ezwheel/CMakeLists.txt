# Ez-Wheel serial protocol codec and wheel link (plain library), and the MotorBridge component.
add_library(engrais_ezwheel STATIC src/protocol.cpp src/wheel_link.cpp src/posix_serial.cpp)
add_library(engrais::ezwheel ALIAS engrais_ezwheel)
target_include_directories(engrais_ezwheel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_ezwheel PUBLIC engrais::safety PRIVATE engrais_warnings)

add_library(engrais_driver_ezwheel OBJECT motor_bridge_component.cpp)
target_link_libraries(engrais_driver_ezwheel PUBLIC engrais::composition engrais::ezwheel
                      engrais_components_support PRIVATE engrais_warnings)
target_link_libraries(engrais_drivers INTERFACE engrais_driver_ezwheel $<TARGET_OBJECTS:engrais_driver_ezwheel>)
