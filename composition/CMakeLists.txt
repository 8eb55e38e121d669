add_library(engrais_composition STATIC
  src/bus.cpp
  src/context.cpp
  src/data_path.cpp
  src/dds_bridge.cpp
  src/dds_loopback.cpp
  src/executor.cpp
  src/graph_include.cpp
  src/graph_loader.cpp
  src/graph_names.cpp
  src/graph_robot.cpp
  src/graph_yaml.cpp
  src/graph_writer.cpp
  src/host.cpp
  src/logger.cpp
  src/pacer.cpp
  src/parameter_table.cpp
  src/parameters.cpp
  src/registry.cpp
  src/repeat_limited_log.cpp
  src/robot_values.cpp)
add_library(engrais::composition ALIAS engrais_composition)
target_include_directories(engrais_composition PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_composition PUBLIC engrais::msgs yaml-cpp fastrtps Threads::Threads
                      PRIVATE engrais::statistics engrais_warnings)
# data_path(): the installed data folder relative to the installed programs, and the sources.
file(RELATIVE_PATH engrais_data_from_bin "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}"
     "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/engrais")
set_property(SOURCE src/data_path.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             ENGRAIS_INSTALLED_DATA_FROM_BIN="${engrais_data_from_bin}"
             ENGRAIS_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}")

# The host binary links every component and driver; the composition code itself knows none.
find_package(CLI11 REQUIRED)
add_executable(engrais-host app/engrais_host.cpp)
target_link_libraries(engrais-host PRIVATE engrais::composition engrais::recording engrais_components engrais_drivers CLI11::CLI11 engrais_warnings)

# engrais-launch (a script): every host of a graph as its own engrais-host, beside it in bin/.
configure_file(app/engrais-launch ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/engrais-launch COPYONLY)
