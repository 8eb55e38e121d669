cmake_minimum_required(VERSION 3.25)
project(engrais VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Every program (engrais-host, engrais-sim, engrais-bench, tests, benchmarks) lands in bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(ENGRAIS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ENGRAIS_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ENGRAIS_BUILD_FUZZ "Build the libFuzzer targets (clang only; the fuzz preset)" OFF)
option(ENGRAIS_WITH_PCL "Use PCL when found (findlines' pcl-ransac, the PCL benchmarks)" ON)
set(ENGRAIS_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address,undefined' or 'thread'")

include(GNUInstallDirs)
include(cmake/EngraisWarnings.cmake)
include(cmake/EngraisDependencies.cmake)

# Folders of the shared reference material (fields, SICK captures) for tests that read it; the
# project ships its own copies of what it needs under launch_cfg/ and tests/data/.
set(ENGRAIS_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

if(ENGRAIS_BUILD_TESTS OR ENGRAIS_BUILD_FUZZ)
  enable_testing()
endif()
if(ENGRAIS_BUILD_TESTS)
  include(GoogleTest)
  include(cmake/EngraisNodeTests.cmake)
endif()

# Layer order: messages, composition core, plain algorithm libraries, adapters, front ends.
add_subdirectory(idl)
add_subdirectory(composition)
add_subdirectory(recording)
add_subdirectory(sim)
add_subdirectory(algorithms)
add_subdirectory(components)
add_subdirectory(drivers)
add_subdirectory(experiments)
if(ENGRAIS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ENGRAIS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ENGRAIS_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# `cmake --install build/release --prefix /opt/engrais`: the three programs and the shipped
# configuration, which they find relative to themselves (composition/data_path.hpp).
install(TARGETS engrais-host engrais-sim engrais-bench engrais-calibrate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY launch_cfg DESTINATION ${CMAKE_INSTALL_DATADIR}/engrais)
install(PROGRAMS composition/app/engrais-launch DESTINATION ${CMAKE_INSTALL_BINDIR})
# systemd units in lib/systemd/system of the prefix (`systemctl link` them, or copy them to
# /etc/systemd/system), written at install time so that they name the prefix actually used.
find_program(ENGRAIS_DISCOVERY_SERVER_PROGRAM fast-discovery-server)
if(NOT ENGRAIS_DISCOVERY_SERVER_PROGRAM)
  set(ENGRAIS_DISCOVERY_SERVER_PROGRAM /usr/bin/fast-discovery-server)
endif()
install(CODE "
  set(ENGRAIS_INSTALL_BIN \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
  set(ENGRAIS_INSTALL_DATA \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/engrais\")
  set(ENGRAIS_DISCOVERY_SERVER \"${ENGRAIS_DISCOVERY_SERVER_PROGRAM}\")
  foreach(unit engrais@.service engrais-discovery-server.service)
    set(to \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/lib/systemd/system/\${unit}\")
    message(STATUS \"Installing: \${to}\")
    configure_file(\"${PROJECT_SOURCE_DIR}/systemd/\${unit}.in\" \"\${to}\" @ONLY)
  endforeach()
")
