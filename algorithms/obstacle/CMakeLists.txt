# engrais::obstacle: what is in the robot's corridor that is not a stem, and when it is clear again.
add_library(engrais_obstacle src/corridor.cpp src/gate.cpp)
add_library(engrais::obstacle ALIAS engrais_obstacle)
target_include_directories(engrais_obstacle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_obstacle PUBLIC engrais::geometry PRIVATE engrais_warnings)
target_compile_features(engrais_obstacle PUBLIC cxx_std_20)
