#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../support/scratch_dir.hpp"
#include "engrais/sim/referee.hpp"
#include "engrais/sim/run_outputs.hpp"
#include "engrais/sim/simulation.hpp"

namespace es = engrais::sim;

namespace {

const std::filesystem::path kFields = ENGRAIS_FIELDS_DIR;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

// A long run need not keep its trajectory: each sample is handed out as it is taken, the same
// samples a kept trajectory holds.
TEST(Referee, TrajectoryNotKeptIsHandedOutSampleBySample) {
  const es::Field field = es::load_field("engrais1", kFields);
  es::SimulationParams params;
  params.seed = 3;
  es::Simulation sim(field, params);
  es::Referee kept(field, {});
  es::RefereeParams streaming;
  streaming.keep_trajectory = false;
  es::Referee streamed(field, streaming);
  std::vector<es::TrajectorySample> taken;
  const auto observe = [&] {
    kept.observe(sim.time(), sim.pose());
    streamed.observe(sim.time(), sim.pose());
    if (streamed.trajectory_fired()) taken.push_back(streamed.last_trajectory_sample());
  };
  observe();
  for (int i = 0; i < 2000; ++i) {
    sim.set_command({0.4, 0.42});
    sim.step();
    observe();
  }
  EXPECT_TRUE(streamed.trajectory().empty());
  ASSERT_EQ(taken.size(), kept.trajectory().size());
  ASSERT_EQ(taken.size(), 201u);  // 10 s at 20 Hz and the t = 0 sample
  for (std::size_t i = 0; i < taken.size(); ++i) {
    EXPECT_EQ(taken[i].t, kept.trajectory()[i].t);
    EXPECT_EQ(taken[i].x, kept.trajectory()[i].x);
    EXPECT_EQ(taken[i].yaw, kept.trajectory()[i].yaw);
  }
}

TEST(RunOutputs, StreamedTrajectoryCsvIsTheWholeWritersBytes) {
  engrais::test_support::ScratchDir dir;
  const std::vector<es::TrajectorySample> samples{
      {0, 0, 0, 0}, {0.05, 0.1, -0.2, 0.3}, {0.1, 1.0 / 3.0, -2.5e-7, -3.14159}};
  es::write_trajectory_csv(dir.path() / "whole.csv", samples);
  {
    es::TrajectoryCsvWriter writer(dir.path() / "streamed.csv");
    for (const auto& s : samples) writer.add(s);
    writer.close();
  }
  EXPECT_EQ(slurp(dir.path() / "streamed.csv"), slurp(dir.path() / "whole.csv"));
  EXPECT_THROW(es::TrajectoryCsvWriter("/nonexistent/dir/t.csv"), std::runtime_error);
}

TEST(RunOutputs, ThinnedTrajectoryIsWholeUpToItsCapacityThenEvenlySpaced) {
  const auto sample = [](std::size_t i) {
    return es::TrajectorySample{static_cast<double>(i), 0.0, 0.0, 0.0};
  };
  es::ThinnedTrajectory short_path(8);
  for (std::size_t i = 0; i < 8; ++i) short_path.add(sample(i));
  ASSERT_EQ(short_path.samples().size(), 8u);
  EXPECT_EQ(short_path.stride(), 1u);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(short_path.samples()[i].t, double(i));

  es::ThinnedTrajectory path(8);
  for (std::size_t i = 0; i < 1001; ++i) path.add(sample(i));
  const auto kept = path.samples();
  // 1001 samples into 8: every 128th (0, 128, ..., 896) and the latest, 1000.
  EXPECT_EQ(path.stride(), 128u);
  ASSERT_EQ(kept.size(), 9u);
  for (std::size_t i = 0; i + 1 < kept.size(); ++i) EXPECT_EQ(kept[i].t, 128.0 * double(i));
  EXPECT_EQ(kept.back().t, 1000.0);
}

TEST(Simulation, IdenticalSeedsGiveIdenticalOutputs) {
  const es::Field field = es::load_field("engrais2", kFields);
  es::SimulationParams params;
  params.robot.slip_sigma = 0.02;
  params.robot.command_noise_sigma = 0.01;
  const auto run = [&](std::uint64_t seed) {
    params.seed = seed;
    es::Simulation sim(field, params);
    es::Referee referee(field, {});
    referee.observe(sim.time(), sim.pose());
    std::vector<float> ranges;
    const auto driver = es::ScriptedDriver::from_commands({{0.0, {0.5, 0.5}}, {3.0, {0.45, 0.5}}});
    while (sim.time() < 6.0) {
      sim.set_command(driver.command_at(sim.time()));
      sim.step();
      referee.observe(sim.time(), sim.pose());
      for (std::size_t i : sim.fired()) {
        ranges.insert(ranges.end(), sim.scan(i).ranges.begin(), sim.scan(i).ranges.end());
      }
    }
    return std::make_pair(referee.trajectory(), ranges);
  };
  const auto a = run(11), b = run(11), c = run(12);
  ASSERT_EQ(a.first.size(), b.first.size());
  for (std::size_t i = 0; i < a.first.size(); ++i) {
    EXPECT_EQ(a.first[i].x, b.first[i].x);
    EXPECT_EQ(a.first[i].y, b.first[i].y);
  }
  EXPECT_EQ(a.second.size(), b.second.size());
  EXPECT_TRUE(
      std::equal(a.second.begin(), a.second.end(), b.second.begin(), b.second.end(),
                 [](float x, float y) { return x == y || (std::isinf(x) && std::isinf(y)); }));
  EXPECT_NE(a.first.back().y, c.first.back().y);
  // 6 s at 20 Hz plus the t = 0 sample; 2 lidars at 40 Hz, scans due at k / 40 for k = 0..240.
  EXPECT_EQ(a.first.size(), 121U);
  EXPECT_EQ(a.second.size(), 2U * 241U * 360U);
}

TEST(Simulation, RejectsSlowPhysics) {
  es::SimulationParams p;
  p.physics_rate_hz = 100;
  EXPECT_THROW(es::Simulation(es::load_field("engrais1", kFields), p), std::invalid_argument);
}

TEST(Simulation, StraightDownLaneZeroDrivesItCleanly) {
  es::SimulationParams p;
  const es::Field field = es::load_field("engrais1", kFields);
  es::Simulation sim(field, p);
  es::Referee referee(field, {});
  es::run_refereed(sim, es::ScriptedDriver::constant({1.0, 1.0}), 12.0, referee);
  const es::Score s = referee.score();
  EXPECT_TRUE(s.crushed.empty());
  EXPECT_EQ(s.lanes_driven, (std::vector<bool>{true, false, false, false, false}));
  EXPECT_LT(s.mse, 1e-20);
  EXPECT_FALSE(s.success);
}

TEST(Outputs, TrajectoryCsvHeaderAndRows) {
  const engrais::test_support::ScratchDir dir;
  const auto path = dir / "traj.csv";
  es::write_trajectory_csv(path, {{0, 0, 0, 0}, {0.05, 0.1, -0.2, 0.3}});
  EXPECT_EQ(slurp(path),
            "t,x,y,yaw\n0.000000,0.000000,0.000000,0.000000\n"
            "0.050000,0.100000,-0.200000,0.300000\n");
  EXPECT_THROW(es::write_trajectory_csv("/nonexistent/dir/t.csv", {}), std::runtime_error);
}

TEST(Outputs, SummaryJsonIsEscapedAndComplete) {
  es::RunSummary s;
  s.field = "engrais3";
  s.label = "ruby \"genetic\"\\\n\x01";
  s.score.crushed = {{4, 1.5, -0.65, 12.25}};
  s.score.lanes_driven = {true, true, false, true, true};
  s.score.mse = std::nan("");
  s.sim_time = 300;
  s.wall_time = 1.5;
  s.extra["findlines_ms_mean"] = 0.125;
  s.notes["algorithm"] = "pearl";
  const std::string j = es::summary_json(s);
  EXPECT_NE(j.find(R"("label": "ruby \"genetic\"\\\n\u0001")"), std::string::npos) << j;
  EXPECT_NE(j.find(R"("success": false)"), std::string::npos);
  EXPECT_NE(j.find(R"("crops_crushed": 1)"), std::string::npos);
  EXPECT_NE(j.find(R"({"plant": 4, "x": 1.5, "y": -0.65, "t": 12.25})"), std::string::npos) << j;
  EXPECT_NE(j.find(R"("lanes_driven": 4)"), std::string::npos);
  EXPECT_NE(j.find(R"("lanes": [true, true, false, true, true])"), std::string::npos);
  EXPECT_NE(j.find(R"("mse": null)"), std::string::npos);
  EXPECT_NE(j.find(R"("real_time_factor": 200)"), std::string::npos);
  EXPECT_NE(j.find(R"("findlines_ms_mean": 0.125)"), std::string::npos);
  EXPECT_NE(j.find(R"("algorithm": "pearl")"), std::string::npos);
  // Balanced braces and brackets outside strings: a cheap structural check.
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (in_string) {
      if (j[i] == '\\')
        ++i;
      else if (j[i] == '"')
        in_string = false;
    } else if (j[i] == '"') {
      in_string = true;
    } else if (j[i] == '{' || j[i] == '[') {
      ++depth;
    } else if (j[i] == '}' || j[i] == ']') {
      --depth;
      EXPECT_GE(depth, 0);
    }
  }
  EXPECT_EQ(depth, 0);
  EXPECT_FALSE(in_string);
}

TEST(Outputs, SvgHasPlantsPathsLegendAndTitle) {
  const es::Field f = es::load_field("engrais3", kFields);
  es::PlotTrajectory a{"pearl", {{0, 0, 0, 0}, {1, 5, 0.1, 0}}, {}};
  es::PlotTrajectory b{"ruby <&>", {{0, 0, 0, 0}, {1, 5, -0.1, 0}}, {{3, 1.0, 0.65, 0.5}}};
  const std::string svg = es::trajectories_svg(f, {a, b}, "engrais3 seed 1");
  auto count = [&](const std::string& needle) {
    std::size_t n = 0;
    for (auto p = svg.find(needle); p != std::string::npos; p = svg.find(needle, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("fill=\"#2ca02c\"/>"), 240U + 1U);  // crops + legend
  EXPECT_EQ(count("fill=\"#d62728\"/>"), 50U + 1U);
  EXPECT_EQ(count("<polyline"), 2U + 5U);  // paths + lane centres
  EXPECT_NE(svg.find("ruby &lt;&amp;&gt; (1 crushed)"), std::string::npos);
  EXPECT_NE(svg.find("engrais3 seed 1"), std::string::npos);
  EXPECT_NE(svg.find("x (m)"), std::string::npos);
  EXPECT_EQ(count("stroke-dasharray"), 5U + 1U);  // lane centres + legend
  EXPECT_EQ(svg.rfind("</svg>\n"), svg.size() - 7);

  const engrais::test_support::ScratchDir dir;
  es::write_trajectory_svg(dir / "one.svg", f, a.samples, {}, "one");
  EXPECT_NE(slurp(dir / "one.svg").find("<polyline"), std::string::npos);
}
