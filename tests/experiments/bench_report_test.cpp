#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../support/scratch_dir.hpp"
#include "engrais/experiments/bench_grid.hpp"
#include "engrais/experiments/bench_report.hpp"

namespace ex = engrais::experiments;

namespace {

// A synthetic grid: 2 algorithms x the 4 paper fields x 20 seeds; rgop succeeds 19 times out of 20
// on engrais1, pearl never on engrais4. Times grow as n^2 for pearl and n for rgop.
std::vector<ex::RunRecord> synthetic() {
  std::vector<ex::RunRecord> records;
  for (std::string a : {"pearl", "rgop"}) {
    for (std::string f : {"engrais1", "engrais2", "engrais3", "engrais4"}) {
      for (std::uint64_t s = 1; s <= 20; ++s) {
        ex::RunRecord r;
        r.algorithm = a;
        r.field = f;
        r.seed = s;
        r.success =
            !(a == "rgop" && f == "engrais1" && s == 7) && !(a == "pearl" && f == "engrais4");
        r.lane_count = 5;
        r.lanes_driven = r.success ? 5 : 3;
        r.mse = 1e-4 * static_cast<double>(s);
        r.mse_samples = 1000;
        r.points_first500 = a == "pearl" ? 100.0 : 40.0;
        r.points_per_scan = r.points_first500 * 0.8;
        r.time_first500_mean_ms = a == "pearl" ? 4.0 + 0.1 * static_cast<double>(s) : 2.0;
        r.time_per_100_points_ms = r.time_first500_mean_ms / r.points_first500 * 100;
        r.final_state = r.success ? "End" : "Lost";
        for (double n = 10; n <= 200; n *= 1.5) {
          const double t = a == "pearl" ? 1e-3 * n * n : 0.05 * n;
          r.loglog.add(n, t);
          r.call_sample.emplace_back(n, t);
        }
        records.push_back(r);
      }
    }
  }
  return records;
}

ex::ReportContext context() {
  ex::ReportContext ctx;
  ctx.command_line = "engrais-bench --out /tmp/x --algorithms pearl,rgop";
  ctx.machine = {"Test CPU 3000", 2, "TestOS 1"};
  ctx.total_wall_s = 123.4;
  ctx.jobs = 2;
  ctx.algorithms = {"pearl", "rgop"};
  ctx.fields = {"engrais1", "engrais2", "engrais3", "engrais4"};
  ctx.seeds = 20;
  return ctx;
}

bool contains(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

}  // namespace

TEST(BenchReport, TablesSetOursNextToThePapers) {
  const std::string md = ex::report_markdown(synthetic(), context());
  // Success, rgop engrais1: 19/20 = 95 %, paper 100 %; Wilson [76, 99] %.
  EXPECT_TRUE(contains(md, "95 % (paper 100 %)<br>19/20, CI [76, 99] %")) << md;
  EXPECT_TRUE(contains(md, "0 % (paper 60 %)<br>0/20, CI [0, 16] %")) << md;
  // Average column: pooled success and the paper's average (the four paper fields are present).
  EXPECT_TRUE(contains(md, "75 % (paper 80 %)<br>60/80")) << md;
  // MSE: mean of 1e-4 .. 20e-4 = 1.05e-3, spread [1e-4, 2e-3].
  EXPECT_TRUE(contains(md, "0.00105 (paper 5.93e-05)<br>n=20, [0.0001, 0.002]")) << md;
  EXPECT_TRUE(contains(md, "100 (paper 90.8)<br>n=20, [100, 100]")) << md;
  EXPECT_TRUE(contains(md, "2 (paper 2.35)")) << md;
  EXPECT_TRUE(contains(md, "5 (paper 5.86)")) << md;  // rgop: 2 ms / 40 points * 100
  for (const char* section : {"1. Success rate", "2. Mean squared error", "3. Average number",
                              "4. Average execution time", "5. Execution time per 100 points"})
    EXPECT_TRUE(contains(md, section)) << section;
  // Exponents of the power-law fit.
  EXPECT_TRUE(contains(md, "| pearl | 2.00 |")) << md;
  EXPECT_TRUE(contains(md, "| rgop | 1.00 |")) << md;
  // Context.
  EXPECT_TRUE(contains(md, "Test CPU 3000, 2 cores; TestOS 1"));
  EXPECT_TRUE(contains(md, "`engrais-bench --out /tmp/x --algorithms pearl,rgop`"));
  EXPECT_TRUE(contains(md, "123.4 s"));
  EXPECT_TRUE(contains(md, "time `findlines` alone, on the wall clock"));
  EXPECT_TRUE(contains(md, "virtual clock"));
  // The failures are listed.
  EXPECT_TRUE(contains(md, "| rgop | engrais1 | 7 | 3/5 | 0 | Lost |")) << md;
}

TEST(BenchReport, NoPaperFiguresForOtherFields) {
  auto records = synthetic();
  for (auto& r : records)
    if (r.field == "engrais2") r.field = "custom";
  auto ctx = context();
  ctx.fields = {"engrais1", "custom", "engrais3", "engrais4"};
  const std::string md = ex::report_markdown(records, ctx);
  EXPECT_TRUE(contains(md, "| Algorithm | engrais1 | custom | engrais3 | engrais4 | Average |"));
  // pearl on custom: 100 % with no paper figure; its average has none either.
  EXPECT_TRUE(contains(md, " 100 %<br>20/20")) << md;
  EXPECT_FALSE(contains(md, "(paper 80 %)")) << md;
}

TEST(BenchReport, RunsCsvIsSortedAndComplete) {
  auto records = synthetic();
  std::reverse(records.begin(), records.end());
  records[0].mse = std::nan("");
  records[0].final_state = "Lost, \"stuck\"";
  const std::string csv = ex::runs_csv(records);
  std::istringstream in(csv);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header.rfind("algorithm,field,seed,success,crops_crushed,lanes_driven,", 0), 0U);
  for (const char* column : {"mse", "points_per_scan", "time_mean_ms", "time_median_ms",
                             "time_p99_ms", "sim_time_s", "wall_time_s", "final_state",
                             "final_reason", "distance_m", "start_x", "start_y", "start_yaw"})
    EXPECT_TRUE(contains(header, column)) << column;
  EXPECT_EQ(first.rfind("pearl,engrais1,1,1,", 0), 0U) << first;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 161);
  EXPECT_TRUE(contains(csv, "\"Lost, \"\"stuck\"\"\"")) << "quoted";
  EXPECT_TRUE(contains(csv, "rgop,engrais4,20,1,0,5,5,,1000,")) << "NaN MSE is empty";
}

TEST(BenchReport, ChartHasAxesLegendAndMedians) {
  const std::string svg = ex::time_vs_points_svg(synthetic(), {"pearl", "rgop"});
  EXPECT_EQ(svg.rfind("<svg", 0), 0U);
  EXPECT_TRUE(contains(svg, "</svg>"));
  EXPECT_TRUE(contains(svg, "pearl (k = 2.00)"));
  EXPECT_TRUE(contains(svg, "rgop (k = 1.00)"));
  EXPECT_TRUE(contains(svg, "<polyline"));
  EXPECT_TRUE(contains(svg, "<circle"));
  EXPECT_TRUE(contains(svg, "input points per call"));
  EXPECT_TRUE(contains(svg, ">100</text>"));  // a decade tick
}

TEST(BenchReport, WritesEveryFile) {
  const engrais::test_support::ScratchDir scratch;
  const auto& dir = scratch.path();
  std::vector<ex::BenchField> fields;
  for (const auto& f : context().fields) {
    ex::BenchField field;
    field.spec = f;
    field.field = engrais::sim::load_field(f, ex::bench_fields_dir());
    fields.push_back(std::move(field));
  }
  auto records = synthetic();
  for (auto& r : records)
    if (r.seed == 1) r.trajectory = {{0, 0, 0, 0}, {1, 1, 0.01, 0}, {2, 2, 0.0, 0}};
  ex::write_bench_outputs(dir, records, context(), fields);
  for (const char* file : {"runs.csv", "report.md", "time_vs_points.svg",
                           "trajectories_engrais1.svg", "trajectories_engrais4.svg"})
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  std::ifstream svg(dir / "trajectories_engrais2.svg");
  std::stringstream ss;
  ss << svg.rdbuf();
  EXPECT_TRUE(contains(ss.str(), "rgop"));
  EXPECT_TRUE(contains(ss.str(), "pearl"));
}

TEST(BenchReport, MachineProbe) {
  const auto m = ex::probe_machine();
  EXPECT_FALSE(m.cpu_model.empty());
  EXPECT_GE(m.cores, 1U);
  EXPECT_FALSE(m.os.empty());
}
