#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "engrais/findlines/line_extractor.hpp"
#include "scenes.hpp"

using namespace engrais::findlines;
using namespace engrais::findlines::testing;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool matches(const engrais::geometry::Line& l, const TrueLine& t, double db, double dangle_deg) {
  return std::abs(l.intercept - t.intercept) <= db &&
         std::abs(std::atan(l.slope) - std::atan(t.slope)) <= dangle_deg * kDeg;
}

// Whether the two rows next to the sensor (rows 2 and 3) are both found.
::testing::AssertionResult finds_nearest_rows(const Result& r, const Scene& s) {
  for (int k : {2, 3}) {
    const TrueLine t = row_in_sensor(s.row_y[static_cast<std::size_t>(k)], s.sensor);
    bool found = false;
    for (const auto& l : r.lines) found = found || matches(l, t, 0.02, 1.0);
    if (!found) {
      std::string msg = "row " + std::to_string(k) + " (b=" + std::to_string(t.intercept) +
                        ", a=" + std::to_string(t.slope) + ") not found in:";
      for (const auto& l : r.lines) {
        msg += " [a=" + std::to_string(l.slope) + " b=" + std::to_string(l.intercept) +
               " n=" + std::to_string(l.support) + "]";
      }
      return ::testing::AssertionFailure() << msg;
    }
  }
  return ::testing::AssertionSuccess();
}

class EachAlgorithm : public ::testing::TestWithParam<std::string_view> {};

std::string param_name(const ::testing::TestParamInfo<std::string_view>& info) {
  std::string s(info.param);
  for (auto& c : s) {
    if (c == '-') c = '_';
  }
  return s;
}

}  // namespace

TEST_P(EachAlgorithm, FindsTheTwoNearestRowsOnCleanScans) {
  const SceneSpec specs[] = {
      {1.5, 0.0, 0.0}, {1.0, 0.15, 10.0}, {1.3, -0.2, -20.0}, {1.5, 0.1, 20.0}};
  for (const auto& base : specs) {
    for (std::uint64_t seed : {1U, 2U}) {
      SceneSpec spec = base;
      spec.seed = seed;
      const Scene scene = make_scene(spec);
      auto ex = make_line_extractor(GetParam(), {}, seed);
      const Result r = ex->extract(scene.points);
      EXPECT_TRUE(finds_nearest_rows(r, scene))
          << "spacing " << spec.spacing << " lateral " << spec.lateral << " yaw " << spec.yaw_deg
          << " seed " << seed;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Findlines, EachAlgorithm, ::testing::ValuesIn(algorithm_names()),
                         param_name);
