#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "../support/scratch_dir.hpp"
#include "engrais/experiments/bench_grid.hpp"
#include "engrais/experiments/bench_options.hpp"

namespace ex = engrais::experiments;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// runs.csv without the columns that time something on the wall clock.
std::string without_time_columns(const std::string& csv) {
  std::istringstream in(csv);
  std::string out, line;
  std::vector<bool> keep;
  const auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : l) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    return cells;
  };
  bool header = true;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    if (header) {
      for (const auto& c : cells)
        keep.push_back(!(c.size() > 3 && c.substr(c.size() - 3) == "_ms") && c != "wall_time_s");
      header = false;
    }
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i < keep.size() && keep[i]) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

int run_bench(const std::string& args) {
  const std::string command = std::string(ENGRAIS_BENCH_BIN) + " " + args + " 2>/dev/null";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(BenchGrid, PlansLongestFirstWithEveryIndexOnce) {
  const auto parsed = ex::parse_bench_args(
      {"engrais-bench", "--out", "x", "--algorithms", "rgop,pearl,rgoppn", "--seeds", "3"});
  const auto jobs = ex::plan_jobs(*parsed.options);
  ASSERT_EQ(jobs.size(), 3U * 4U * 3U);
  std::set<std::size_t> indices;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    indices.insert(jobs[i].index);
    if (i > 0) {
      EXPECT_GE(jobs[i - 1].cost, jobs[i].cost);
    }
  }
  EXPECT_EQ(indices.size(), jobs.size());
  EXPECT_EQ(*indices.rbegin(), jobs.size() - 1);
  EXPECT_EQ(parsed.options->algorithms[jobs.front().algorithm], "pearl");
  EXPECT_NE(parsed.options->algorithms[jobs.back().algorithm], "pearl");
  // Canonical index: (algorithm * fields + field) * seeds + seed offset.
  for (const auto& j : jobs) EXPECT_EQ(j.index, (j.algorithm * 4 + j.field) * 3 + (j.seed - 1));
}

TEST(BenchGrid, BadArgumentsExit2) {
  const engrais::test_support::ScratchDir scratch;
  const std::string out = "--out " + (scratch / "bad").string();
  EXPECT_EQ(run_bench(out + " --algorithms quartz"), 2);
  EXPECT_EQ(run_bench(out + " --fields nowhere.csv"), 2);
  EXPECT_EQ(run_bench(out + " --seeds 0"), 2);
  EXPECT_FALSE(std::filesystem::exists(scratch / "bad"));
}

// One lane of engrais1 with rgop, two seeds on two threads, then again on one thread: the files
// are there and everything but the wall-clock columns is identical.
TEST(BenchGrid, TinyRealGridIsReproducible) {
  const engrais::test_support::ScratchDir scratch;
  const auto& base = scratch.path();
  const std::string common = " --algorithms rgop --fields engrais1 --seeds 2 --lanes 1";
  ASSERT_EQ(run_bench("--out " + (base / "a").string() + common + " --jobs 2"), 0);
  ASSERT_EQ(run_bench("--out " + (base / "b").string() + common + " --jobs 1"), 0);
  for (const char* file :
       {"runs.csv", "report.md", "time_vs_points.svg", "trajectories_engrais1.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(base / "a" / file)) << file;
    EXPECT_TRUE(std::filesystem::exists(base / "b" / file)) << file;
  }
  const std::string a = slurp(base / "a" / "runs.csv"), b = slurp(base / "b" / "runs.csv");
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 3);
  EXPECT_EQ(without_time_columns(a), without_time_columns(b));
  EXPECT_NE(a.find("rgop,engrais1,1,"), std::string::npos);
  EXPECT_NE(a.find("rgop,engrais1,2,"), std::string::npos);
  // The seeds differ, so the runs do.
  std::istringstream rows(without_time_columns(a));
  std::string header, row1, row2;
  std::getline(rows, header);
  std::getline(rows, row1);
  std::getline(rows, row2);
  EXPECT_NE(row1.substr(row1.find(',', 14)), row2.substr(row2.find(',', 14)));
  const std::string report = slurp(base / "a" / "report.md");
  EXPECT_NE(report.find("(paper 100 %)"), std::string::npos);
  EXPECT_NE(report.find("| lanes per run | 1 ("), std::string::npos);
}

// A generated field goes through the whole grid like a paper field, under its own name, with
// no paper figure to compare with.
TEST(BenchGrid, RunsAGeneratedField) {
  const engrais::test_support::ScratchDir scratch;
  const auto& base = scratch.path();
  ASSERT_EQ(run_bench("--out " + base.string() +
                      " --algorithms rgop --fields generated:engrais3:5 --seeds 1 --lanes 1"),
            0);
  const std::string runs = slurp(base / "runs.csv");
  EXPECT_NE(runs.find("rgop,engrais3-gen5,1,1,0,1,"), std::string::npos) << runs;
  EXPECT_TRUE(std::filesystem::exists(base / "trajectories_engrais3-gen5.svg"));
  EXPECT_EQ(slurp(base / "report.md").find("(paper"), std::string::npos);
}
