#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "../support/scratch_dir.hpp"
#include "engrais/experiments/bench_options.hpp"

namespace ex = engrais::experiments;

namespace {

ex::BenchOptions parse(std::vector<std::string> args) {
  args.insert(args.begin(), "engrais-bench");
  auto parsed = ex::parse_bench_args(args);
  EXPECT_TRUE(parsed.options.has_value());
  return parsed.options ? *parsed.options : ex::BenchOptions{};
}

std::string error_of(std::vector<std::string> args) {
  args.insert(args.begin(), "engrais-bench");
  try {
    ex::parse_bench_args(args);
  } catch (const ex::BenchArgError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(BenchOptions, DefaultsArePaperGrid) {
  const auto o = parse({"--out", "/tmp/x"});
  EXPECT_EQ(o.algorithms, (std::vector<std::string>{"pearl", "ruby", "ruby-genetic", "rgop",
                                                    "rgoppn", "rgoppni"}));
  ASSERT_EQ(o.fields.size(), 4U);
  EXPECT_EQ(o.fields[0].field.name, "engrais1");
  EXPECT_EQ(o.fields[3].field.name, "engrais4");
  EXPECT_EQ(o.seeds, 20);
  EXPECT_EQ(o.first_seed, 1U);
  EXPECT_EQ(o.run_count(), 480U);
  EXPECT_EQ(o.jobs, std::max(1U, std::thread::hardware_concurrency()));
  EXPECT_FALSE(o.max_time.has_value());
  EXPECT_FALSE(o.lanes.has_value());
  EXPECT_EQ(o.out_dir, "/tmp/x");
}

TEST(BenchOptions, ListsAndNumbers) {
  const auto o =
      parse({"--out", "d", "--algorithms", "rgop,pearl", "--fields", "engrais2", "--seeds", "3",
             "--first-seed", "7", "--jobs", "5", "--max-time", "12.5", "--lanes", "1"});
  EXPECT_EQ(o.algorithms, (std::vector<std::string>{"rgop", "pearl"}));
  ASSERT_EQ(o.fields.size(), 1U);
  EXPECT_EQ(o.fields[0].spec, "engrais2");
  EXPECT_EQ(o.seeds, 3);
  EXPECT_EQ(o.first_seed, 7U);
  EXPECT_EQ(o.jobs, 5U);
  EXPECT_DOUBLE_EQ(*o.max_time, 12.5);
  EXPECT_EQ(*o.lanes, 1);
  EXPECT_EQ(o.run_count(), 6U);
  EXPECT_NE(o.command_line.find("--algorithms rgop,pearl"), std::string::npos);
}

TEST(BenchOptions, TheRecordedCommandHoldsNoPathOfThisMachine) {
  const auto parsed = ex::parse_bench_args(
      {"/home/someone/build/release/bin/engrais-bench", "--out", "/tmp/run 7", "--seeds", "2"});
  ASSERT_TRUE(parsed.options);
  EXPECT_EQ(parsed.options->command_line, "engrais-bench --out OUT --seeds 2");
  EXPECT_EQ(parsed.options->out_dir, "/tmp/run 7");  // the run itself writes where it was told
  const auto eq = ex::parse_bench_args({"engrais-bench", "--out=/tmp/x"});
  ASSERT_TRUE(eq.options);
  EXPECT_EQ(eq.options->command_line, "engrais-bench --out=OUT");
}

TEST(BenchOptions, AcceptsFieldCsv) {
  const engrais::test_support::ScratchDir scratch;
  const auto& dir = scratch.path();
  const auto field = engrais::sim::load_field("engrais3", ex::bench_fields_dir());
  engrais::sim::write_field_csv(field, dir / "my field.csv");
  const auto o = parse({"--out", "d", "--fields", "engrais1," + (dir / "my field.csv").string()});
  ASSERT_EQ(o.fields.size(), 2U);
  EXPECT_EQ(o.fields[1].field.name, "my field");
  EXPECT_EQ(o.fields[1].field.plants.size(), field.plants.size());
  EXPECT_NE(o.command_line.find("'"), std::string::npos);  // the space is quoted
}

TEST(BenchOptions, AcceptsGeneratedFields) {
  const auto o = parse({"--out", "d", "--fields", "engrais4,generated:engrais4:3"});
  ASSERT_EQ(o.fields.size(), 2U);
  EXPECT_EQ(o.fields[1].spec, "generated:engrais4:3");
  EXPECT_EQ(o.fields[1].field.name, "engrais4-gen3");
  EXPECT_NE(error_of({"--out", "d", "--fields", "generated:engrais9"}).find("'generated:engrais9'"),
            std::string::npos);
}

TEST(BenchOptions, RejectsBadArguments) {
  EXPECT_NE(error_of({}).find("--out"), std::string::npos);
  EXPECT_NE(
      error_of({"--out", "d", "--algorithms", "rgop,quartz"}).find("unknown algorithm 'quartz'"),
      std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--algorithms", "rgop,rgop"}).find("twice"), std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--algorithms", "rgop,"}).find("empty item"),
            std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--fields", "engrais9"}).find("'engrais9'"), std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--fields", "engrais1,engrais1"}).find("named 'engrais1'"),
            std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--seeds", "0"}).find("--seeds 0"), std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--seeds", "-3"}).find("--seeds"), std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--seeds", "two"}).find("--seeds"), std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--jobs", "0"}).find("--jobs"), std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--max-time", "0"}).find("--max-time"), std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--lanes", "0"}).find("--lanes"), std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--first-seed", "-1"}).find("--first-seed"), std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--bogus"}).find("bogus"), std::string::npos);
  EXPECT_NE(error_of({"--out", "d", "--graph", "/no/such.yaml"}).find("--graph"),
            std::string::npos);
}

TEST(BenchOptions, HelpHasNoOptions) {
  const auto parsed = ex::parse_bench_args({"engrais-bench", "--help"});
  EXPECT_FALSE(parsed.options.has_value());
  EXPECT_NE(parsed.help.find("--algorithms"), std::string::npos);
}

TEST(BenchOptions, SplitAndShellJoin) {
  EXPECT_EQ(ex::split_list("a", "--x"), std::vector<std::string>{"a"});
  EXPECT_EQ(ex::split_list("a,b,c", "--x"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_THROW(ex::split_list("", "--x"), ex::BenchArgError);
  EXPECT_THROW(ex::split_list(",a", "--x"), ex::BenchArgError);
  EXPECT_EQ(ex::shell_join({"bench", "--out", "/tmp/a b", "it's"}),
            "bench --out '/tmp/a b' 'it'\\''s'");
}
