# Every dependency is a Debian 12 package (scripts/install-deps.sh installs them); nothing is downloaded.
find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)

# PCL is optional: it brings findlines' "pcl-ransac" (PCL's RANSAC line model) and the benchmarks
# that compare with PCL (its kd-tree against the neighbourhood sweep); nothing else uses it.
# scripts/install-deps.sh installs it, so the default build has both. PCLConfig drags VTK targets
# onto the link line, which --as-needed drops again.
set(ENGRAIS_HAVE_PCL OFF)
if(ENGRAIS_WITH_PCL)
  find_package(PCL 1.13 QUIET COMPONENTS common sample_consensus kdtree search)
  if(PCL_FOUND)
    set(ENGRAIS_HAVE_PCL ON)
    message(STATUS "PCL ${PCL_VERSION} found: findlines has pcl-ransac, the PCL benchmarks are built")
  else()
    message(STATUS "PCL 1.13 not found: no pcl-ransac algorithm and no PCL benchmarks "
                   "(install libpcl-dev, e.g. with scripts/install-deps.sh, then reconfigure)")
  endif()
else()
  message(STATUS "ENGRAIS_WITH_PCL=OFF: no pcl-ransac algorithm and no PCL benchmarks")
endif()
add_link_options(LINKER:--as-needed)

if(ENGRAIS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(ENGRAIS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
