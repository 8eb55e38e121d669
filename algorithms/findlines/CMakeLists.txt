add_library(engrais_findlines
  src/alpha_expansion.cpp
  src/clustering.cpp
  src/engine.cpp
  src/line_extractor.cpp
  src/line_fit.cpp
  src/min_cut.cpp
  src/neighbourhood.cpp
  src/params.cpp
  src/repeat.cpp)
add_library(engrais::findlines ALIAS engrais_findlines)
target_include_directories(engrais_findlines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_findlines
  PUBLIC engrais::geometry
  PRIVATE Eigen3::Eigen engrais_warnings)
