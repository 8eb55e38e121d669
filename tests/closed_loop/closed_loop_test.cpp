// The whole simulation graph closed loop on the virtual clock: the robot drives a paper field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/scratch_dir.hpp"

#include "engrais/composition/error.hpp"
#include "engrais/experiments/sim_run.hpp"
#include "engrais/findlines/pcl_ransac.hpp"

namespace engrais::experiments {
namespace {

// A whole field driven end to end: every lane, no crop touched, and an in-lane MSE near what the
// run measures (the bound is about 1.5 times the measured value, so that a lane followed a few
// millimetres off, which the paper's tolerance would still accept, fails).
void expect_clean_drive(const std::string& field, const std::string& algorithm, std::uint64_t seed,
                        double mse_bound) {
  SimRunRequest request;
  request.field = field;
  request.algorithm = algorithm;
  request.seed = seed;
  const SimRunResult result = run_simulation(request);
  const auto& score = result.summary.score;
  EXPECT_TRUE(score.success);
  EXPECT_EQ(score.lanes_driven_count(), 5U);
  EXPECT_TRUE(score.crushed.empty()) << score.crushed.size() << " crops crushed";
  EXPECT_GT(score.mse, 0.0);
  EXPECT_LE(score.mse, mse_bound);
  EXPECT_EQ(result.summary.notes.at("final_state"), "End");
  EXPECT_EQ(result.summary.notes.at("profile"), "realistic");
  EXPECT_GT(result.summary.extra.at("findlines_calls"), 1000.0);
}

TEST(ClosedLoop, Engrais1WithRgopDrivesEveryLaneWithoutCrushing) {
  // Measured 3.3e-5 (5.7 mm RMS) in the realistic world (slip, command noise); the paper's RGOP
  // figure is 6.5e-5.
  expect_clean_drive("engrais1", "rgop", 1, 5e-5);
}

// Once 57 crops crushed: the selector's initialisation paired a 4-6 point line 0.2 m from the
// robot with a row, and the robot followed a lane centre 0.12 m off.
TEST(ClosedLoop, Engrais2WithRgoppniSeed14FollowsTheTrueLaneCentre) {
  expect_clean_drive("engrais2", "rgoppni", 14, 3e-4);  // measured 2.0e-4 (realistic world)
}

// Once steered into a row where it ends ahead of the robot: a line through its last stems and a
// weed restarted the lane filter.
TEST(ClosedLoop, Engrais4WithRubySeed4KeepsOutOfTheEndingRow) {
  // Measured 4.5e-4 in the realistic world (2.8e-4 before the wheel clearance counted the
  // plants standing inside their rows: the robot now keeps off them, away from the centre line).
  expect_clean_drive("engrais4", "ruby", 4, 6.7e-4);
}

// pcl-ransac is selectable in the product: the graph's findlines run it and the robot follows a
// lane with its lines (measured on seed 1: 1 lane, nothing crushed, MSE 2.4e-5).
TEST(ClosedLoop, Engrais1WithPclRansacDrivesALaneWithoutCrushing) {
  if (!findlines::pcl_ransac_available()) GTEST_SKIP() << "this build has no PCL";
  SimRunRequest request;
  request.field = "engrais1";
  request.algorithm = "pcl-ransac";
  request.lanes = 1;
  const SimRunResult result = run_simulation(request);
  const auto& score = result.summary.score;
  EXPECT_TRUE(score.success);
  EXPECT_EQ(score.lanes_driven_count(), 1U);
  EXPECT_TRUE(score.crushed.empty()) << score.crushed.size() << " crops crushed";
  EXPECT_LE(score.mse, 4e-5);
  EXPECT_EQ(result.summary.notes.at("final_state"), "End");
}

TEST(ClosedLoop, SameSeedGivesTheSameTrajectoryBitForBit) {
  SimRunRequest request;
  // Weeds, slip, command noise, lidar noise and dropped returns (the realistic default): plenty
  // of randomness to get wrong.
  request.field = "engrais3";
  request.algorithm = "rgoppn";
  request.seed = 7;
  request.max_time = 40.0;
  const SimRunResult a = run_simulation(request);
  const SimRunResult b = run_simulation(request);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  ASSERT_GT(a.trajectory.size(), 700U);
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    ASSERT_EQ(a.trajectory[i].x, b.trajectory[i].x) << "sample " << i;
    ASSERT_EQ(a.trajectory[i].y, b.trajectory[i].y) << "sample " << i;
    ASSERT_EQ(a.trajectory[i].yaw, b.trajectory[i].yaw) << "sample " << i;
  }
  // And the seed matters: another seed draws other noise, so the path differs somewhere.
  request.seed = 8;
  const SimRunResult c = run_simulation(request);
  bool differs = c.trajectory.size() != a.trajectory.size();
  for (std::size_t i = 0; !differs && i < a.trajectory.size(); ++i)
    differs = a.trajectory[i].y != c.trajectory[i].y;
  EXPECT_TRUE(differs);
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// engrais-sim keeps no history (a soak's memory stays flat); the files it writes must be those of
// a run that keeps everything.
TEST(ClosedLoop, RunWithoutHistoryWritesTheSameTrajectoryFiles) {
  test_support::ScratchDir dir;
  SimRunRequest request;
  request.field = "engrais1";
  request.seed = 2;
  request.max_time = 30.0;
  request.out_dir = dir.path() / "kept";
  const SimRunResult kept = run_simulation(request);
  request.out_dir = dir.path() / "streamed";
  request.keep_history = false;
  const SimRunResult streamed = run_simulation(request);
  EXPECT_EQ(kept.trajectory.size(), 601u);  // 30 s at 20 Hz and the t = 0 sample
  EXPECT_TRUE(streamed.trajectory.empty());
  EXPECT_TRUE(streamed.findlines_calls.empty());
  EXPECT_FALSE(kept.findlines_calls.empty());
  const std::string csv = slurp(dir.path() / "kept" / "trajectory.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 602);
  EXPECT_EQ(slurp(dir.path() / "streamed" / "trajectory.csv"), csv);
  EXPECT_EQ(slurp(dir.path() / "streamed" / "trajectory.svg"),
            slurp(dir.path() / "kept" / "trajectory.svg"));
  const auto& k = kept.summary.extra;
  const auto& s = streamed.summary.extra;
  EXPECT_EQ(s.at("findlines_calls"), k.at("findlines_calls"));
  EXPECT_EQ(s.at("points_per_scan_mean"), k.at("points_per_scan_mean"));
  // Wall times of two runs differ; the histogram's median is only checked to be a time.
  EXPECT_GT(s.at("findlines_time_median_s"), 0.0);
  EXPECT_GE(s.at("findlines_time_p99_s"), s.at("findlines_time_median_s"));
}

TEST(ClosedLoop, BadRequestsAreErrors) {
  SimRunRequest request;
  request.field = "no-such-field";
  EXPECT_ANY_THROW(run_simulation(request));
  request.field = "engrais1";
  request.algorithm = "no-such-algorithm";
  EXPECT_ANY_THROW(run_simulation(request));
  request.algorithm = "rgop";
  request.profile = "noisy";
  try {
    run_simulation(request);
    ADD_FAILURE() << "an unknown profile was accepted";
  } catch (const composition::GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("parameter 'profile'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_pose("1,2"), std::invalid_argument);
  EXPECT_THROW(parse_pose("1,2,x"), std::invalid_argument);
  const geometry::Pose2 p = parse_pose("0.5,-0.25,0.1");
  EXPECT_DOUBLE_EQ(p.x, 0.5);
  EXPECT_DOUBLE_EQ(p.y, -0.25);
  EXPECT_DOUBLE_EQ(p.yaw, 0.1);
}

}  // namespace
}  // namespace engrais::experiments
