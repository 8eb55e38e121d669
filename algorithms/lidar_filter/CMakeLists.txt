add_library(engrais_lidar_filter src/lidar_filter.cpp)
add_library(engrais::lidar_filter ALIAS engrais_lidar_filter)
target_include_directories(engrais_lidar_filter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_lidar_filter PUBLIC engrais::geometry PRIVATE engrais_warnings)
