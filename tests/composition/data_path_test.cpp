// data_path(): an explicit ENGRAIS_DATA_DIR first, the installed layout next, the source tree
// last; a missing file is reported under the last root.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../support/scratch_dir.hpp"
#include "engrais/composition/data_path.hpp"

namespace fs = std::filesystem;
using engrais::composition::data_path;
using engrais::composition::data_roots;

namespace {

struct ScopedDataDir {
  explicit ScopedDataDir(const fs::path& dir) { ::setenv("ENGRAIS_DATA_DIR", dir.c_str(), 1); }
  ~ScopedDataDir() { ::unsetenv("ENGRAIS_DATA_DIR"); }
  ScopedDataDir(const ScopedDataDir&) = delete;
  ScopedDataDir& operator=(const ScopedDataDir&) = delete;
};

}  // namespace

TEST(DataPath, FindsTheShippedConfigurationInTheSourceTree) {
  ::unsetenv("ENGRAIS_DATA_DIR");
  EXPECT_EQ(data_path("launch_cfg/sim.yaml"),
            fs::path(ENGRAIS_SOURCE_TREE) / "launch_cfg/sim.yaml");
  EXPECT_EQ(data_roots().back(), fs::path(ENGRAIS_SOURCE_TREE));
}

TEST(DataPath, AnExplicitDataDirComesFirstAndFallsThroughWhenItLacksTheFile) {
  const engrais::test_support::ScratchDir scratch;
  const fs::path dir = scratch.path();
  fs::create_directories(dir / "launch_cfg");
  std::ofstream(dir / "launch_cfg/sim.yaml") << "graph: {name: override}\n";
  const ScopedDataDir scoped(dir);
  EXPECT_EQ(data_roots().front(), dir);
  EXPECT_EQ(data_path("launch_cfg/sim.yaml"), dir / "launch_cfg/sim.yaml");
  EXPECT_EQ(data_path("launch_cfg/robot.yaml"),
            fs::path(ENGRAIS_SOURCE_TREE) / "launch_cfg/robot.yaml");
}

TEST(DataPath, AMissingFileIsNamedUnderTheLastRoot) {
  ::unsetenv("ENGRAIS_DATA_DIR");
  const fs::path missing = data_path("launch_cfg/no_such_file.yaml");
  EXPECT_EQ(missing, fs::path(ENGRAIS_SOURCE_TREE) / "launch_cfg/no_such_file.yaml");
  EXPECT_FALSE(fs::exists(missing));
}
