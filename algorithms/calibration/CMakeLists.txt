# Lidar mount calibration from a drive along a lane (engrais-calibrate's estimator).
add_library(engrais_calibration src/mount_calibration.cpp)
add_library(engrais::calibration ALIAS engrais_calibration)
target_include_directories(engrais_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_calibration
  PUBLIC engrais::geometry engrais::navigation
  PRIVATE Eigen3::Eigen engrais_warnings)
