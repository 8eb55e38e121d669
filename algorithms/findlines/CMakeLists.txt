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
# Sequential RANSAC on PCL's line model, only when PCL was found (cmake/EngraisDependencies.cmake).
if(ENGRAIS_HAVE_PCL)
  target_sources(engrais_findlines PRIVATE src/pcl_ransac.cpp)
  target_compile_definitions(engrais_findlines PRIVATE ENGRAIS_FINDLINES_HAVE_PCL=1)
  target_link_libraries(engrais_findlines PRIVATE pcl_common pcl_sample_consensus)
endif()
