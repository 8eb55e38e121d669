add_library(engrais_geometry INTERFACE)
add_library(engrais::geometry ALIAS engrais_geometry)
target_include_directories(engrais_geometry INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
