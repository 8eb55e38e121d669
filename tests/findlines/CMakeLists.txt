add_executable(engrais_findlines_tests
  clustering_test.cpp
  line_fit_test.cpp
  neighbourhood_test.cpp
  alpha_expansion_test.cpp
  min_cut_test.cpp
  extractors_test.cpp
  repeat_test.cpp
  pcl_ransac_test.cpp)
target_include_directories(engrais_findlines_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(engrais_findlines_tests PRIVATE
  engrais::findlines engrais::lidar_filter Boost::headers Eigen3::Eigen GTest::gtest_main engrais_warnings)
gtest_discover_tests(engrais_findlines_tests DISCOVERY_TIMEOUT 60)
