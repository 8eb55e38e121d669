// engrais-bench --suite stress: its options, how a failure is explained, and the suite on two
// tiny runs through the binary.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engrais/experiments/bench_options.hpp"
#include "engrais/experiments/stress_report.hpp"

namespace ex = engrais::experiments;
namespace es = engrais::sim;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run_bench(const std::string& args) {
  const std::string command = std::string(ENGRAIS_BENCH_BIN) + " " + args + " 2>/dev/null";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

ex::BenchOptions parse(std::vector<std::string> args) {
  args.insert(args.begin(), {"engrais-bench", "--out", "x"});
  return *ex::parse_bench_args(args).options;
}

}  // namespace

TEST(StressSuite, OptionsDrawTheFieldsWithTheirSeedsAndLanes) {
  const ex::BenchOptions o = parse({"--suite", "stress", "--fields", "3", "--first-seed", "5"});
  EXPECT_EQ(o.suite, ex::BenchSuite::stress);
  EXPECT_TRUE(o.start_jitter);
  ASSERT_EQ(o.fields.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(o.fields[i].field.name, "family-gen" + std::to_string(5 + i));
    EXPECT_EQ(*o.fields[i].seed, 5 + i);
    EXPECT_EQ(*o.fields[i].lanes, o.fields[i].field.layout.lane_count());
  }
  const ex::BenchOptions capped =
      parse({"--suite", "stress", "--fields", "2", "--lanes", "2", "--no-start-jitter"});
  EXPECT_FALSE(capped.start_jitter);
  for (const auto& f : capped.fields) EXPECT_EQ(*f.lanes, 2);
  EXPECT_EQ(parse({"--suite", "stress"}).fields.size(),
            static_cast<std::size_t>(ex::kDefaultStressFields));
  EXPECT_TRUE(parse({"--start-jitter", "--fields", "engrais1"}).start_jitter);
  EXPECT_FALSE(parse({"--fields", "engrais1"}).start_jitter);
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--suite", "stress", "--seeds", "2"},
        {"--suite", "stress", "--fields", "engrais1"},
        {"--suite", "stress", "--fields", "0"},
        {"--suite", "marathon"}}) {
    std::vector<std::string> args{"engrais-bench", "--out", "x"};
    args.insert(args.end(), bad.begin(), bad.end());
    EXPECT_THROW(ex::parse_bench_args(args), ex::BenchArgError) << bad[bad.size() - 1];
  }
}

TEST(StressSuite, FailuresAreExplainedWithCauseAndPlace) {
  const es::Field f = es::load_field("engrais1", ex::bench_fields_dir());
  ex::RunRecord ok;
  ok.success = true;
  ok.distance_m = 100.0;
  EXPECT_TRUE(ex::explain_failure(ok, f).cause.empty());

  ex::RunRecord lost;
  lost.final_state = "Lost";
  lost.final_reason = "no usable line for 1.50 s";
  lost.lanes_driven = 2;
  lost.lane_count = 5;
  lost.final_pose = {6.0, 1.6, 0.0};
  lost.distance_m = 30.0;
  const auto why = ex::explain_failure(lost, f);
  EXPECT_EQ(why.cause, "Lost: no usable line for 1.50 s (lanes driven 2/5)");
  EXPECT_EQ(why.lane, 1);
  EXPECT_EQ(why.x, 6.0);

  ex::RunRecord crushed;
  crushed.crops_crushed = 1;
  crushed.crushed = {{7, 3.0, 0.75, 12.5}};
  crushed.trajectory = {{12.0, 2.9, 0.4, 0.0}, {12.5, 3.0, 0.5, 0.0}, {13.0, 3.1, 0.6, 0.0}};
  crushed.lanes_driven = crushed.lane_count = 5;
  crushed.final_state = "End";
  const auto where = ex::explain_failure(crushed, f);
  EXPECT_EQ(where.cause, "1 crop crushed: (3.00, 0.75) at 12.5 s");
  EXPECT_EQ(where.y, 0.5);  // the robot's place at the crush, not the crop's
  EXPECT_EQ(where.lane, 0);

  ex::RunRecord timed_out = lost;
  timed_out.final_state = "FollowLane";
  timed_out.final_reason.clear();
  timed_out.sim_time_s = 1800.0;
  EXPECT_EQ(ex::explain_failure(timed_out, f).cause,
            "time limit (1800 s) in state FollowLane (lanes driven 2/5)");

  EXPECT_EQ(ex::distance_per_failure({&ok, &lost, &crushed}), 130.0 / 2.0);
  EXPECT_TRUE(std::isinf(ex::distance_per_failure({&ok})));
}

// Two family fields, one lane each, 40 s of simulated time: too short for any field of the
// family (10 m at least at 0.22 m/s), so both runs fail on the time limit and must be listed.
TEST(StressSuite, TwoTinyRunsGiveTheReportTheCsvAndTheFigures) {
  const auto base = std::filesystem::temp_directory_path() / "engrais_bench_stress_test";
  std::filesystem::remove_all(base);
  ASSERT_EQ(run_bench("--out " + base.string() +
                      " --suite stress --fields 2 --first-seed 3 --lanes 1 --algorithms rgop "
                      "--max-time 40 --jobs 2"),
            0);
  const std::string runs = slurp(base / "runs.csv");
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 3) << runs;
  EXPECT_NE(runs.find("rgop,family-gen3,3,0,"), std::string::npos) << runs;
  EXPECT_NE(runs.find("rgop,family-gen4,4,0,"), std::string::npos) << runs;
  EXPECT_NE(runs.find("time limit (40 s) in state"), std::string::npos) << runs;
  const std::string report = slurp(base / "report.md");
  EXPECT_NE(report.find("| rgop | 2 | 0 (0 %)"), std::string::npos) << report;
  EXPECT_NE(report.find("2 failed run(s)"), std::string::npos) << report;
  EXPECT_NE(report.find("[svg](failures/family-gen3_rgop.svg)"), std::string::npos) << report;
  EXPECT_TRUE(std::filesystem::exists(base / "failures" / "family-gen3_rgop.svg"));
  EXPECT_TRUE(std::filesystem::exists(base / "failures" / "family-gen4_rgop.svg"));
  const std::string fields = slurp(base / "fields.csv");
  EXPECT_NE(fields.find("family-gen4,generated:family:4,4,"), std::string::npos) << fields;
  std::filesystem::remove_all(base);
}
