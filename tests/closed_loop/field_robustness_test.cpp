// Closed-loop runs of the whole simulation graph on fields unlike the paper's: holes in both
// rows, curved rows, a lane pattern, and a start off the lane centre and turned. Each field is
// written by the test (row ids included) into its own scratch folder.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "engrais/experiments/sim_run.hpp"

namespace engrais::experiments {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir =
      fs::temp_directory_path() / ("engrais_" + std::string(info->test_suite_name()) + "_" +
                                   info->name() + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

struct FieldShape {
  double spacing = 1.2;  // m between rows
  int rows = 4;
  double length = 14.0;                   // m
  double step = 0.25;                     // m between crops in a row
  double hole_from = 0.0, hole_to = 0.0;  // m along the rows, in every row
  double sag = 0.0;  // m the rows bow at their middle (a circular arc, approximately)
  int weeds = 40;
  std::vector<std::pair<double, double>> more_weeds;  // at these (x, y), anywhere
  std::vector<double> row_starts;  // m: row k's first crop at row_starts[k] (default 0)
};

// Rows of crops with a little sowing scatter, weeds between them; the `row` column names each
// crop's row so that scoring follows curved rows.
fs::path write_field(const FieldShape& f, const std::string& name) {
  const fs::path path = scratch(name);
  std::ofstream out(path);
  out << "x,y,kind,radius,row\n";
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  const auto bow = [&](double x) {
    const double u = 2.0 * x / f.length - 1.0;
    return f.sag * (1.0 - u * u);
  };
  for (int k = 0; k < f.rows; ++k)
    for (double x = k < static_cast<int>(f.row_starts.size()) ? f.row_starts[k] : 0.0;
         x <= f.length + 1e-9; x += f.step) {
      if (x >= f.hole_from && x < f.hole_to) continue;
      out << x << "," << (k - 0.5) * f.spacing + bow(x) + jitter(rng) << ",crop,0.02," << k << "\n";
    }
  std::uniform_real_distribution<double> wx(0.0, f.length), wy(0.0, 1.0);
  for (int i = 0; i < f.weeds; ++i) {
    const double x = wx(rng);
    // Between two rows, at least 0.15 m from either, so a weed never sits on a crop.
    const int lane = static_cast<int>(wy(rng) * (f.rows - 1));
    const double y = lane * f.spacing + (wy(rng) - 0.5) * (f.spacing - 0.3);
    out << x << "," << y + bow(x) << ",weed,0.01,\n";
  }
  for (const auto& [x, y] : f.more_weeds) out << x << "," << y << ",weed,0.02,\n";
  return path;
}

SimRunResult drive(const fs::path& field, int lanes, const std::string& algorithm = "rgop") {
  SimRunRequest request;
  request.field = field.string();
  request.algorithm = algorithm;
  request.seed = 3;
  request.lanes = lanes;
  return run_simulation(request);
}

void expect_clean_success(const SimRunResult& r) {
  const auto& s = r.summary.score;
  EXPECT_TRUE(s.success) << r.summary.notes.at("final_state");
  EXPECT_TRUE(s.crushed.empty()) << s.crushed.size() << " crops crushed";
  EXPECT_EQ(r.summary.notes.at("final_state"), "End");
}

// One rgop run of the family field `seed` (the run seed too), from `start`, as the stress suite
// drives it.
SimRunResult run_family_field(unsigned seed, int lanes, geometry::Pose2 start, double max_time) {
  SimRunRequest request;
  request.field = "generated:family:" + std::to_string(seed);
  request.algorithm = "rgop";
  request.seed = seed;
  request.lanes = lanes;
  request.start = start;
  request.max_time = max_time;
  return run_simulation(request);
}

TEST(FieldRobustness, ThreeMetreHoleInBothRowsIsCrossedOnOdometry) {
  FieldShape f;
  f.hole_from = 5.0;
  f.hole_to = 8.0;
  const auto r = drive(write_field(f, "hole.csv"), 2);
  expect_clean_success(r);
  // The hole leaves no row within reach of a line for a while: the run must not have stopped
  // for it (a hold would show as a longer run than the same field without the hole).
  FieldShape whole;
  const auto plain = drive(write_field(whole, "whole.csv"), 2);
  EXPECT_LT(r.summary.sim_time, plain.summary.sim_time + 10.0);
  // Cross-track error stays that of a field without a hole, within 1 cm RMS.
  EXPECT_LT(std::sqrt(r.summary.score.mse), std::sqrt(plain.summary.score.mse) + 0.01);
}

TEST(FieldRobustness, CurvedRowsAreFollowedAndScored) {
  FieldShape f;
  f.length = 16.0;
  f.sag = 0.3;  // a radius of about 16^2 / (8 * 0.3) = 107 m
  const auto r = drive(write_field(f, "curved.csv"), 2);
  expect_clean_success(r);
  // RMS to the curved lane centre line: 3.2 cm measured since the wheel clearance keeps off the
  // plants standing inside their rows (under 3 cm before).
  EXPECT_LT(std::sqrt(r.summary.score.mse), 0.035);
}

TEST(FieldRobustness, LanePatternVisitsItsLanes) {
  FieldShape f;
  f.rows = 6;
  f.length = 8.0;
  SimRunRequest request;
  request.field = write_field(f, "pattern.csv").string();
  request.algorithm = "rgop";
  request.seed = 2;
  request.pattern = "S-2L-1R-F";  // lanes 0, then 2 (left, forward), then 3 (right, backward)
  const auto r = run_simulation(request);
  expect_clean_success(r);
  const auto& driven = r.summary.score.lanes_driven;
  ASSERT_EQ(driven.size(), 5u);
  EXPECT_TRUE(driven[0] && driven[2] && driven[3]);
  EXPECT_FALSE(driven[1]) << "the pattern skips lane 1";
  EXPECT_EQ(r.summary.notes.at("lanes_required"), "0,2,3");
}

TEST(FieldRobustness, OffCentreTurnedStartBeforeTheRowsFindsItsLane) {
  // engrais2's 1.0 m rows leave a centred wheel 0.15 m; this start has the robot 1 m before the
  // first plants, 8 cm left of the lane centre and turned 0.2 rad to the left. The start is what
  // is tested: the first lane, driven end to end without a crop touched.
  SimRunRequest request;
  request.field = "engrais2";
  request.algorithm = "rgop";
  request.seed = 4;
  request.lanes = 1;
  request.start = geometry::Pose2{-1.0, 0.08, 0.2};
  const auto r = run_simulation(request);
  expect_clean_success(r);
}

TEST(FieldRobustness, SparseRowsFromBeforeThemPastWeedsInLine) {
  // Rows 1.37 m apart with a plant every 0.85 m, the robot 2.4 m before them, 0.15 m left of its
  // lane's centre and turned 0.25 rad to the right. The left row of its lane starts 3 m later
  // than the others (ragged ends): seen from there, the rows either side of the robot are
  // twice the spacing apart, no lane, and the robot must creep closer. Two weeds as large as
  // the plants stand in its way, 0.9 m apart along the rows: each has the other for a row
  // neighbour, and a creep that took them for a row's plants would wait before them for good.
  // The first lane, driven end to end without a crop touched, is what is tested.
  FieldShape f;
  f.spacing = 1.37;
  f.step = 0.85;
  f.length = 10.0;
  f.weeds = 20;
  f.more_weeds = {{-1.3, 0.17}, {-0.4, 0.13}};
  f.row_starts = {0.0, 3.0, 0.0, 0.0};
  SimRunRequest request;
  request.field = write_field(f, "sparse.csv").string();
  request.algorithm = "rgop";
  request.seed = 5;
  request.lanes = 1;
  request.start = geometry::Pose2{-2.4, 0.15, -0.25};
  expect_clean_success(run_simulation(request));
}

TEST(FieldRobustness, ARowAndWeedsHalfALaneFromItAreNotTakenForALane) {
  // A field of the family (rows 1.11 m apart, curved, 398 weeds), the robot put down 2.5 m
  // before its rows and turned 0.2 rad, a line of weeds along its lane's middle in front of it
  // hiding the right row. A lane bound below the robot's width took the left row and those weeds
  // for a lane 0.64 m wide: the robot entered with its left wheel on the row (first crop at 35 s)
  // and drove every lane so, 190 crops. Now it waits before the rows (a weed on the right row's
  // band stands in its path), which is what is tested: no crop touched in the first minute.
  const auto r = run_family_field(10733, 4, {-2.51, -0.004, -0.2008}, 60.0);
  EXPECT_TRUE(r.summary.score.crushed.empty())
      << r.summary.score.crushed.size() << " crops crushed, " << r.summary.notes.at("final_reason");
}

TEST(FieldRobustness, TwoWeedsInLineInItsLaneDoNotHoldTheRobotBeforeIt) {
  // A field of the family (rows 1.56 m apart, sparse, ragged ends), the robot put down 1.75 m
  // before its rows and turned 0.28 rad. Once it stands in its lane two weeds in line halfway
  // across it, 1.5 m apart, read as a row between the lane's two rows: the selector refused its
  // only pair and the robot waited in Initial for the whole run. Now it enters the lane.
  const auto r = run_family_field(11003, 5, {-1.7507, 0.1476, 0.2832}, 150.0);
  EXPECT_TRUE(r.summary.score.crushed.empty())
      << r.summary.score.crushed.size() << " crops crushed";
  EXPECT_NE(r.summary.notes.at("final_state"), "Initial") << r.summary.notes.at("final_reason");
}

TEST(FieldRobustness, ARobotPutDownTurnedBeforeSparseRowsCreepsAlongThemNotOntoARow) {
  // A field of the family (rows 1.27 m apart, a plant every 0.82 m), the robot put down 3 m
  // before its rows and turned 0.30 rad. The plants showed the rows' direction in some periods
  // only, and in the others the robot crept on straight: 0.3 m sideways by the rows, its right
  // wheel on a row, where no lane can be found and that row's first plant held it in Initial
  // for the whole run. Now it keeps the direction it saw and enters its lane.
  const auto r = run_family_field(11101, 8, {-2.9729, -0.1105, -0.3048}, 120.0);
  EXPECT_TRUE(r.summary.score.crushed.empty())
      << r.summary.score.crushed.size() << " crops crushed";
  EXPECT_NE(r.summary.notes.at("final_state"), "Initial") << r.summary.notes.at("final_reason");
}

TEST(FieldRobustness, AfterATurnWithNoRowInViewTheRowsAreSoughtWhereTheEstimatePutsThem) {
  // A field of the family (rows 1.2 m apart, bowed 2 m over 54 m, ragged ends), from the
  // bench's start. At the far end no row is in view through the turn, and the selector locked
  // onto a line of row ends 0.65 rad across the rows: its slots too steep for the new lane's
  // rows ever to match, the robot (its estimate right but never corrected) crept into the lane
  // until its uncertainty stopped it, and 30 s later the mission ended Lost. Now the slots
  // follow the estimate while nothing is found, and the lane's rows are found again.
  const auto r = run_family_field(11209, 3, {-1.5065, -0.1878, -0.1283}, 560.0);
  EXPECT_TRUE(r.summary.score.crushed.empty())
      << r.summary.score.crushed.size() << " crops crushed";
  EXPECT_EQ(r.summary.notes.at("final_state"), "Backward") << r.summary.notes.at("final_reason");
}

TEST(FieldRobustness, BadPatternsAreNamed) {
  SimRunRequest request;
  request.pattern = "S-0L-F";
  EXPECT_THROW(run_simulation(request), std::invalid_argument);
  request.pattern = "S-1R-F";  // right of a forward lane leaves the field toward -y
  try {
    run_simulation(request);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leaves the field"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace engrais::experiments
