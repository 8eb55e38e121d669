// Alpha-expansion on the energy of equation (1) (docs/design/findlines.md). The original
// "expansion" was a greedy nearest-line labelling that ignored the smoothness term; these tests
// check the real one.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "engrais/findlines/alpha_expansion.hpp"

using namespace engrais::findlines;
using engrais::geometry::PointSet;

namespace {

struct Instance {
  PointSet points;
  std::vector<LineCoefficients> lines;
  Neighbourhood nb;
  LabellingProblem problem() const { return {points, lines, &nb, 1.0, 0.6}; }
};

Instance random_instance(std::mt19937_64& rng, std::size_t n, std::size_t lines, double lambda) {
  std::uniform_real_distribution<double> u(0.0, 2.0), slope(-0.5, 0.5);
  Instance in;
  for (std::size_t j = 0; j < lines; ++j) in.lines.push_back({slope(rng), u(rng)});
  std::uniform_int_distribution<std::size_t> pick(0, lines - 1);
  std::normal_distribution<double> noise(0.0, 0.2);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = u(rng);
    const auto& l = in.lines[pick(rng)];
    in.points.push_back({x, l.slope * x + l.intercept + noise(rng), 1.0});
  }
  build_knn_neighbourhood(in.points, 4, 0.5, lambda, in.nb);
  return in;
}

}  // namespace

TEST(AlphaExpansion, EnergyNeverIncreasesFromOneExpansionToTheNext) {
  std::mt19937_64 rng(11);
  AlphaExpansion expansion;
  for (int trial = 0; trial < 60; ++trial) {
    const auto in = random_instance(rng, 20 + static_cast<std::size_t>(trial) * 3,
                                    2 + static_cast<std::size_t>(trial % 5), 0.5 + trial % 3);
    std::vector<std::int32_t> labels(in.points.size());
    if (trial % 2 == 0) {
      greedy_labelling(in.problem(), labels);
    } else {
      std::fill(labels.begin(), labels.end(), kOutlierLabel);
    }
    std::vector<double> trace;
    expansion.run(in.problem(), labels, 10, &trace);
    ASSERT_GE(trace.size(), 2U);
    for (std::size_t i = 1; i < trace.size(); ++i) {
      EXPECT_LE(trace[i], trace[i - 1] + 1e-9) << "trial " << trial << " step " << i;
    }
    EXPECT_NEAR(trace.back(), labelling_energy(in.problem(), labels), 1e-9);
  }
}

TEST(AlphaExpansion, BeatsOrMatchesTheGreedyLabelling) {
  std::mt19937_64 rng(5);
  AlphaExpansion expansion;
  int strictly_better = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto in = random_instance(rng, 60, 4, 2.0);
    std::vector<std::int32_t> labels(in.points.size());
    greedy_labelling(in.problem(), labels);
    const double greedy = labelling_energy(in.problem(), labels);
    expansion.run(in.problem(), labels, 10);
    const double after = labelling_energy(in.problem(), labels);
    EXPECT_LE(after, greedy + 1e-9);
    if (after < greedy - 1e-6) ++strictly_better;
  }
  EXPECT_GT(strictly_better, 10) << "the smoothness term should matter on these instances";
}

TEST(AlphaExpansion, ResultIsALocalMinimumOfEveryExpansionMove) {
  // Brute force over every subset that could switch to each alpha: none lowers the energy.
  std::mt19937_64 rng(2);
  AlphaExpansion expansion;
  for (int trial = 0; trial < 25; ++trial) {
    const auto in = random_instance(rng, 9, 3, 1.0 + trial % 3);
    const auto pr = in.problem();
    std::vector<std::int32_t> labels(in.points.size(), kOutlierLabel);
    expansion.run(pr, labels, 20);
    const double e = labelling_energy(pr, labels);
    for (std::int32_t alpha = kOutlierLabel; alpha < 3; ++alpha) {
      for (std::uint32_t subset = 1; subset < (1U << in.points.size()); ++subset) {
        auto moved = labels;
        for (std::size_t p = 0; p < moved.size(); ++p) {
          if (subset & (1U << p)) moved[p] = alpha;
        }
        EXPECT_GE(labelling_energy(pr, moved), e - 1e-9) << "trial " << trial << " alpha " << alpha;
      }
    }
  }
}

TEST(AlphaExpansion, WithoutSmoothnessItIsTheNearestLine) {
  std::mt19937_64 rng(9);
  auto in = random_instance(rng, 50, 3, 1.0);
  const LabellingProblem pr{in.points, in.lines, nullptr, 1.0, 0.6};
  std::vector<std::int32_t> greedy(in.points.size()), expanded(in.points.size(), kOutlierLabel);
  greedy_labelling(pr, greedy);
  AlphaExpansion expansion;
  expansion.run(pr, expanded, 10);
  EXPECT_NEAR(labelling_energy(pr, expanded), labelling_energy(pr, greedy), 1e-9);
}

TEST(AlphaExpansion, InadmissibleStartLabelsBecomeOutliers) {
  const PointSet pts{{0.0, 0.0, 1.0}, {1.0, 5.0, 1.0}};
  const std::vector<LineCoefficients> lines{{0.0, 0.0}};
  const LabellingProblem pr{pts, lines, nullptr, 1.0, 0.2};
  std::vector<std::int32_t> labels{0, 0};  // the second point is 5 m from the line
  EXPECT_EQ(labelling_energy(pr, labels), std::numeric_limits<double>::infinity());
  AlphaExpansion expansion;
  expansion.run(pr, labels, 3);
  EXPECT_EQ(labels[0], 0);
  EXPECT_EQ(labels[1], kOutlierLabel);
  std::vector<std::int32_t> wrong_size(3);
  EXPECT_THROW(expansion.run(pr, wrong_size, 3), std::invalid_argument);
}
