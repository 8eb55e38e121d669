# engrais::sim: the simulated field (plants, robot, lidars, scoring, run outputs) as a plain library.
add_library(engrais_sim
  src/field.cpp
  src/shared_field.cpp
  src/field_generator.cpp
  src/field_spec.cpp
  src/field_lines.cpp
  src/field_family.cpp
  src/obstacles.cpp
  src/plant_index.cpp
  src/lidar.cpp
  src/robot.cpp
  src/scoring.cpp
  src/referee.cpp
  src/scripted_driver.cpp
  src/simulation.cpp
  src/profile.cpp
  src/run_outputs.cpp
)
add_library(engrais::sim ALIAS engrais_sim)
target_include_directories(engrais_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_sim
  PUBLIC engrais::geometry
  PRIVATE engrais_warnings Boost::headers Eigen3::Eigen)
# Boost.Geometry 1.74 includes a few headers Boost itself marks deprecated; keep the build quiet.
target_compile_definitions(engrais_sim PRIVATE BOOST_ALLOW_DEPRECATED_HEADERS)
target_compile_features(engrais_sim PUBLIC cxx_std_20)
