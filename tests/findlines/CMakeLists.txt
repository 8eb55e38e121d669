add_executable(test_findlines
  test_lidar_filter.cpp
  test_clustering.cpp
  test_line_fit.cpp
  test_neighbourhood.cpp
  test_alpha_expansion.cpp
  test_min_cut.cpp
  test_extractors.cpp
  test_repeat.cpp)
target_include_directories(test_findlines PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(test_findlines PRIVATE
  engrais::findlines engrais::lidar_filter Boost::headers Eigen3::Eigen GTest::gtest_main engrais_warnings)
gtest_discover_tests(test_findlines DISCOVERY_TIMEOUT 60)
