#include "engrais/navigation/fuzzy_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

namespace nav = engrais::navigation;

namespace {

const std::string kFll = std::string(ENGRAIS_LAUNCH_CFG_DIR) + "/fuzzy/engrais_controller.fll";
// data/README.md says where the golden grid comes from (not from this FLL file).
constexpr double kPi = 3.1415926535;  // the value the golden grid was computed with

TEST(FuzzyController, MatchesGoldenGrid) {
  const auto fc = nav::FuzzyController::from_file(kFll);
  std::ifstream in(std::string(ENGRAIS_NAV_TEST_DATA_DIR) + "/fuzzy_golden_grid.csv");
  ASSERT_TRUE(in.good());
  std::string line;
  std::getline(in, line);  // header
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    double ratio = 0, deg = 0, left = 0, right = 0;
    char c = 0;
    ss >> ratio >> c >> deg >> c >> left >> c >> right;
    const auto out = fc.evaluate(ratio, deg * kPi / 180.0);
    ASSERT_TRUE(out.has_value()) << line;
    EXPECT_NEAR(out->left, left, 1e-3) << line;
    EXPECT_NEAR(out->right, right, 1e-3) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 117);  // 9 ratios x 13 angles
}

TEST(FuzzyController, ScalesToMetresPerSecond) {
  const auto fc = nav::FuzzyController::from_file(kFll, 0.5);
  const auto raw = fc.evaluate(0.0, 0.0);
  const auto cmd = fc.command(0.0, 0.0);
  ASSERT_TRUE(raw && cmd);
  EXPECT_NEAR(raw->left, 0.8885, 1e-3);
  EXPECT_NEAR(cmd->left, 0.5 * raw->left, 1e-12);
  EXPECT_NEAR(cmd->right, 0.5 * raw->right, 1e-12);
}

TEST(FuzzyController, NonFiniteInputNeverReachesWheels) {
  const auto fc = nav::FuzzyController::from_file(kFll);
  EXPECT_FALSE(fc.command(std::nan(""), 0.0).has_value());
  EXPECT_FALSE(fc.command(0.0, INFINITY).has_value());
  // Out-of-range inputs are clamped (saturating ramps), not rejected.
  const auto a = fc.evaluate(5.0, 0.0), b = fc.evaluate(1.0, 0.0);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(a->left, b->left, 1e-9);
}

TEST(FuzzyController, BadFileNamesIt) {
  try {
    (void)nav::FuzzyController::from_file("/nonexistent/x.fll");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.fll"), std::string::npos);
  }
  EXPECT_THROW((void)nav::FuzzyController::from_string("Engine: x\n"), std::runtime_error);
}

TEST(FuzzyController, CopyIsIndependent) {
  const auto fc = nav::FuzzyController::from_file(kFll);
  const nav::FuzzyController copy = fc;
  const auto a = fc.evaluate(0.3, 0.1), b = copy.evaluate(0.3, 0.1);
  ASSERT_TRUE(a && b);
  EXPECT_DOUBLE_EQ(a->left, b->left);
}

}  // namespace
