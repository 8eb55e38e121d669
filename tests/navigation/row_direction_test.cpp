#include "engrais/navigation/row_direction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lidar_returns.hpp"

namespace nav = engrais::navigation;
using engrais::geometry::PointSet;
using namespace engrais::test;

namespace {

struct Tally {
  int found = 0, wrong = 0;
};

// Sparse rows at -0.3, 0 and 0.2 rad among `weed_count` weeds, 20 draws of each.
Tally sparse_rows_among_weeds(int weed_count, const nav::RowDirectionParams& p = {}) {
  Tally t;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    for (double angle : {-0.3, 0.0, 0.2}) {
      auto points = rows_ahead(angle, 0.94, 0.58, 0.07, rng);
      const auto w = weeds(weed_count, rng);
      points.insert(points.end(), w.begin(), w.end());
      const auto d = nav::row_direction(points, p);
      if (d && std::abs(*d - angle) < 0.06) ++t.found;
      if (d && !(std::abs(*d - angle) < 0.06)) ++t.wrong;
    }
  }
  return t;
}

TEST(RowDirection, FindsSparseScatteredRowsAmongWeeds) {
  // Rows 0.94 m apart, a plant every 0.58 m with 7 cm of scatter (a field where the lines
  // findlines returns from 2.6 m before the rows are as often across them), about as many
  // weeds as plants in view. Counting lidar returns rather than objects finds 23 and is wrong 8
  // times: the nearest objects decide.
  const Tally many = sparse_rows_among_weeds(14);
  EXPECT_GE(many.found, 30);  // of 60
  EXPECT_LE(many.wrong, 10);
  // Half as many weeds as plants.
  const Tally few = sparse_rows_among_weeds(7);
  EXPECT_GE(few.found, 40);
  EXPECT_LE(few.wrong, 12);
}

TEST(RowDirection, ANearWeedLineDoesNotOutweighTheRowsFurtherOn) {
  // A lidar returns an object as more points the nearer it is: three weeds in a line across
  // the rows, 1-2.4 m ahead, return as many points as a dozen plants further on. Counting
  // returns finds the rows 7 times of 20 and the weeds' line 11 times.
  int found = 0, wrong = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    const double angle = -0.3;
    auto points = rows_ahead(angle, 1.45, 0.7, 0.05, rng);
    seen(1.0, 0.4, rng, points);
    seen(1.6, 0.64, rng, points);
    seen(2.4, 0.96, rng, points);
    const auto w = weeds(6, rng);
    points.insert(points.end(), w.begin(), w.end());
    const auto d = nav::row_direction(points);
    if (d && std::abs(*d - angle) < 0.06) ++found;
    if (d && !(std::abs(*d - angle) < 0.06)) ++wrong;
  }
  EXPECT_GE(found, 12);  // of 20
  EXPECT_LE(wrong, 7);
}

TEST(RowDirection, WeedsAloneShowNoRows) {
  int found = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    if (nav::row_direction(weeds(80, rng))) ++found;
  }
  EXPECT_LE(found, 1);
  EXPECT_FALSE(nav::row_direction({}));
  EXPECT_FALSE(nav::row_direction({{2.0, 0.0}, {2.5, 0.0}}));  // too few pairs to tell
}

}  // namespace
