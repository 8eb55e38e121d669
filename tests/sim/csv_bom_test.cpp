// "CSV UTF-8" from a spreadsheet starts with a byte-order mark; both of the simulator's CSV
// readers take such a file as if the mark were not there.
#include <gtest/gtest.h>

#include <sstream>

#include "engrais/sim/field.hpp"
#include "engrais/sim/scripted_driver.hpp"

namespace es = engrais::sim;

TEST(CsvByteOrderMark, AFieldWithABomReadsLikeOneWithout) {
  const std::string plants = "0,-0.5,crop,0.02\n0,0.5,crop,0.02\n1,0,weed,0.01\n";
  std::istringstream with("\xEF\xBB\xBFx,y,kind,radius\n" + plants);
  std::istringstream without("x,y,kind,radius\n" + plants);
  const es::Field a = es::parse_field_csv(with, "bom.csv");
  const es::Field b = es::parse_field_csv(without, "plain.csv");
  ASSERT_EQ(a.plants.size(), 3u);
  EXPECT_EQ(a.crop_count(), b.crop_count());
  EXPECT_EQ(a.weed_count(), b.weed_count());
  EXPECT_DOUBLE_EQ(a.plants[2].x, 1.0);
  EXPECT_EQ(a.layout.row_count, b.layout.row_count);
}

TEST(CsvByteOrderMark, OnlyAtTheStartOfTheHeader) {
  std::istringstream in(
      "x,y,kind,radius\n\xEF\xBB\xBF"
      "0,0,crop,0.02\n");
  EXPECT_THROW(es::parse_field_csv(in, "bom.csv"), es::FieldError);
}

TEST(CsvByteOrderMark, AScriptWithABomReadsLikeOneWithout) {
  std::istringstream in("\xEF\xBB\xBFt,left,right\n0,0.1,0.1\n1,0,0\n");
  EXPECT_EQ(es::ScriptedDriver::from_csv(in, "bom.csv").commands().size(), 2u);
}
