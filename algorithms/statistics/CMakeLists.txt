add_library(engrais_statistics INTERFACE)
add_library(engrais::statistics ALIAS engrais_statistics)
target_include_directories(engrais_statistics INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
