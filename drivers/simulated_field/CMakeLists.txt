add_library(engrais_driver_simulated_field OBJECT simulated_field_component.cpp
            simulated_field_parameters.cpp
            simulated_field_robot_values.cpp sim_referee_component.cpp
            scripted_drive_component.cpp)
target_include_directories(engrais_driver_simulated_field PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_driver_simulated_field
  PUBLIC engrais::composition engrais::sim engrais::statistics engrais_components_support
         engrais::navigation
  PRIVATE engrais_warnings)
# Usage requirements through the OBJECT library, objects through TARGET_OBJECTS (an OBJECT
# library's objects do not travel through an INTERFACE link on their own).
target_link_libraries(engrais_drivers INTERFACE engrais_driver_simulated_field
                      $<TARGET_OBJECTS:engrais_driver_simulated_field>)
