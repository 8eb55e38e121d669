#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/scratch_dir.hpp"
#include "engrais/sim/field.hpp"

namespace es = engrais::sim;

namespace {

const std::filesystem::path kFields = ENGRAIS_FIELDS_DIR;

std::string error_of(const std::string& text, const std::string& source = "bad.csv") {
  std::istringstream in(text);
  try {
    es::parse_field_csv(in, source);
  } catch (const es::FieldError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Field, LoadsTheFourPaperFieldsByName) {
  const int crops[] = {240, 360, 240, 334};
  const int weeds[] = {0, 0, 50, 100};
  const double spacing[] = {1.5, 1.0, 1.3, 1.0};
  for (int i = 0; i < 4; ++i) {
    const std::string name = "engrais" + std::to_string(i + 1);
    const es::Field f = es::load_field(name, kFields);
    EXPECT_EQ(f.name, name);
    EXPECT_EQ(f.crop_count(), static_cast<std::size_t>(crops[i])) << name;
    EXPECT_EQ(f.weed_count(), static_cast<std::size_t>(weeds[i])) << name;
    EXPECT_DOUBLE_EQ(f.layout.row_spacing, spacing[i]) << name;
    EXPECT_DOUBLE_EQ(f.layout.lane_y(0), 0.0) << name;
    EXPECT_EQ(f.layout.lane_count(), 5) << name;
    EXPECT_NEAR(f.layout.lane_y(4), 4 * spacing[i], 1e-12) << name;
  }
}

TEST(Field, ScientificNotationIsRead) {
  const es::Field f = es::load_field("engrais3", kFields);
  bool found = false;
  for (const es::Plant& p : f.plants) found |= std::abs(p.y - 7.21325703513e-05) < 1e-15;
  EXPECT_TRUE(found);
}

TEST(Field, DerivedLayoutMatchesTheNominalOne) {
  for (int i = 1; i <= 4; ++i) {
    const std::string name = "engrais" + std::to_string(i);
    const es::Field f = es::load_field_csv(kFields / (name + ".csv"));  // no metadata: derived
    const auto nominal = *es::paper_field_layout(name);
    EXPECT_EQ(f.layout.row_count, 6) << name;
    EXPECT_NEAR(f.layout.row_spacing, nominal.row_spacing, 0.01) << name;
    EXPECT_NEAR(f.layout.first_row_y, nominal.first_row_y, 0.02) << name;
  }
}

TEST(Field, ResolvesAPathToo) {
  const auto path = kFields / "engrais2.csv";
  EXPECT_EQ(es::resolve_field_path(path.string(), "/nonexistent"), path);
  EXPECT_EQ(es::resolve_field_path("engrais2", kFields), path);
  EXPECT_THROW(es::resolve_field_path("engrais9", kFields), es::FieldError);
  EXPECT_THROW(es::resolve_field_path("engrais1", "/nonexistent"), es::FieldError);
}

TEST(Field, WriteRoundTrips) {
  const es::Field f = es::load_field("engrais3", kFields);
  const engrais::test_support::ScratchDir dir;
  const auto path = dir / "roundtrip.csv";
  es::write_field_csv(f, path);
  const es::Field g = es::load_field_csv(path, f.layout);
  ASSERT_EQ(g.plants.size(), f.plants.size());
  for (std::size_t i = 0; i < f.plants.size(); ++i) {
    EXPECT_EQ(g.plants[i].x, f.plants[i].x);
    EXPECT_EQ(g.plants[i].y, f.plants[i].y);
    EXPECT_EQ(g.plants[i].kind, f.plants[i].kind);
  }
}

TEST(FieldErrors, EmptyFile) {
  EXPECT_EQ(error_of(""), "bad.csv:1: empty file (expected header x,y,kind,radius)");
}

TEST(FieldErrors, MissingColumn) {
  EXPECT_EQ(error_of("x,y,kind\n0,0,crop\n"), "bad.csv:1: missing column 'radius' in header");
}

TEST(FieldErrors, NonNumericValue) {
  const std::string e = error_of("x,y,kind,radius\n0,-0.5,crop,0.02\n0.3,abc,crop,0.02\n");
  EXPECT_EQ(e, "bad.csv:3: column 'y': 'abc' is not a number");
}

TEST(FieldErrors, UnknownKind) {
  const std::string e = error_of("x,y,kind,radius\n0,-0.5,crop,0.02\n0.3,0.5,tree,0.02\n");
  EXPECT_EQ(e, "bad.csv:3: unknown kind 'tree' (expected crop, weed, box, post or person)");
}

TEST(FieldErrors, NoCrops) {
  const std::string e = error_of("x,y,kind,radius\n0,-0.5,weed,0.02\n0.3,0.5,weed,0.02\n");
  EXPECT_EQ(e, "bad.csv:3: no crop in the file");
}

TEST(FieldErrors, HeaderOnly) {
  EXPECT_EQ(error_of("x,y,kind,radius\n"), "bad.csv:1: no crop in the file");
}

TEST(FieldErrors, WrongFieldCountAndBadRadius) {
  EXPECT_EQ(error_of("x,y,kind,radius\n0,0,crop\n"), "bad.csv:2: expected 4 fields, got 3");
  EXPECT_EQ(error_of("x,y,kind,radius\n0,0,crop,-1\n"), "bad.csv:2: radius must be positive");
}

TEST(FieldErrors, FileNameIsInTheMessage) {
  const engrais::test_support::ScratchDir dir;
  const auto path = dir / "bad_field.csv";
  std::ofstream(path) << "x,y,kind,radius\n1,2,crop,0.02\n1,nan,crop,0.02\n";
  try {
    es::load_field_csv(path);
    FAIL() << "no exception";
  } catch (const es::FieldError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ":3: column 'y': 'nan' is not a number");
  }
  EXPECT_THROW(es::load_field_csv(path), es::FieldError);  // missing file
}

TEST(FieldErrors, SingleRowCannotGiveASpacing) {
  const std::string e = error_of("x,y,kind,radius\n0,0,crop,0.02\n1,0,crop,0.02\n");
  EXPECT_NE(e.find("bad.csv:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("single row"), std::string::npos) << e;
}
