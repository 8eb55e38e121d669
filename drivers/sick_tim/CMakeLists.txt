# SICK TiM CoLa B codec (plain library) and the SickTim component (TCP, polled from a timer).
add_library(engrais_sick_tim STATIC src/cola_b.cpp src/scan_clock.cpp src/tcp_client.cpp)
add_library(engrais::sick_tim ALIAS engrais_sick_tim)
target_include_directories(engrais_sick_tim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_sick_tim PRIVATE engrais_warnings)

add_library(engrais_driver_sick_tim OBJECT sick_tim_component.cpp)
target_link_libraries(engrais_driver_sick_tim PUBLIC engrais::composition engrais::sick_tim
                      engrais_components_support PRIVATE engrais_warnings)
target_link_libraries(engrais_drivers INTERFACE engrais_driver_sick_tim $<TARGET_OBJECTS:engrais_driver_sick_tim>)
