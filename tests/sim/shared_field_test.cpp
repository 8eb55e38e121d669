// load_shared_field: the simulated field and its referee in one process judge one load of the
// field; a field nobody holds any more is loaded afresh.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engrais/sim/shared_field.hpp"

namespace engrais::sim {
namespace {

TEST(SharedField, OneLoadWhileHeldThenAFreshOne) {
  const auto first = load_shared_field("engrais1", ENGRAIS_FIELDS_DIR);
  const auto again = load_shared_field("engrais1", ENGRAIS_FIELDS_DIR);
  EXPECT_EQ(first.get(), again.get());
  EXPECT_EQ(first->plants.size(), load_field("engrais1", ENGRAIS_FIELDS_DIR).plants.size());
  EXPECT_NE(load_shared_field("engrais2", ENGRAIS_FIELDS_DIR).get(), first.get());

  // A file rewritten once nobody holds its field is read again.
  const auto csv = std::filesystem::temp_directory_path() / "engrais_shared_field_test.csv";
  std::ofstream(csv) << "x,y,kind,radius\n0,0.75,crop,0.02\n1,0.75,crop,0.02\n"
                        "0,-0.75,crop,0.02\n1,-0.75,crop,0.02\n";
  std::size_t plants = load_shared_field(csv.string(), ENGRAIS_FIELDS_DIR)->plants.size();
  EXPECT_EQ(plants, 4u);
  std::ofstream(csv) << "x,y,kind,radius\n0,0.75,crop,0.02\n1,0.75,crop,0.02\n2,0.75,crop,0.02\n"
                        "0,-0.75,crop,0.02\n1,-0.75,crop,0.02\n";
  plants = load_shared_field(csv.string(), ENGRAIS_FIELDS_DIR)->plants.size();
  EXPECT_EQ(plants, 5u);
  std::filesystem::remove(csv);
}

}  // namespace
}  // namespace engrais::sim
