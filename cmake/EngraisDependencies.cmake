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

# PCL is used for the sequential-RANSAC baseline and kd-tree searches; PCLConfig drags 38 VTK
# targets onto the link line, which --as-needed drops again.
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search sample_consensus filters segmentation)
add_link_options(LINKER:--as-needed)

if(ENGRAIS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(ENGRAIS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
