// `steplab compare`: the rankings it generates from the capability searches
// (on hand-made search results), and bad flags exit 2 before any output.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../../lib/cli/capability_search.h"
#include "../../lib/cli/process_pool.h"

namespace steplab::cli {
namespace {

namespace fs = std::filesystem;

CriterionCapability Limit(std::optional<double> max_n, std::optional<double> first_n) {
  CriterionCapability c;
  c.max_recoverable_force_n = max_n;
  c.first_failure_n = first_n;
  c.bracketed = first_n.has_value();
  return c;
}

TEST(RankByCapability, SeparatedBracketsRankStrictly) {
  const CapabilityRanking r = RankByCapability(
      {{"ismpc", Limit(319, 320)}, {"dcm", Limit(400, std::nullopt)}});
  ASSERT_EQ(r.order.size(), 2u);
  EXPECT_EQ(r.order[0].name, "dcm");
  EXPECT_EQ(r.strictly_more, (std::vector<bool>{true}));
  EXPECT_EQ(RankingKey(r), "dcm > ismpc");
}

TEST(RankByCapability, OnlyOverlappingBracketsTie) {
  // The limits lie in [319, 320) and [320, 321): disjoint, so b ranks first.
  EXPECT_EQ(RankingKey(RankByCapability({{"a", Limit(319, 320)}, {"b", Limit(320, 321)}})),
            "b > a");
  // Both never failed up to the maximum: no ranking.
  const CapabilityRanking both =
      RankByCapability({{"b", Limit(400, std::nullopt)}, {"a", Limit(400, std::nullopt)}});
  EXPECT_EQ(both.strictly_more, (std::vector<bool>{false}));
  EXPECT_EQ(RankingKey(both), "a ≈ b");
  // A bracket inside another one.
  EXPECT_EQ(RankingKey(RankByCapability({{"wide", Limit(100, 200)}, {"narrow", Limit(150, 151)}})),
            "narrow ≈ wide");
}

TEST(RankByCapability, NominalFailureRanksLast) {
  const CapabilityRanking r =
      RankByCapability({{"fails", Limit(std::nullopt, 0)}, {"holds", Limit(41, 42)}});
  EXPECT_EQ(r.order[0].name, "holds");
  EXPECT_EQ(RankingKey(r), "holds > fails");
}

TEST(RankByCapability, CriteriaCanDisagree) {
  // The measured situation of issue #16 along x: capture favours the DCM
  // controller, vrp_feasible IS-MPC.
  const std::string capture = RankingKey(
      RankByCapability({{"dcm", Limit(400, std::nullopt)}, {"ismpc", Limit(319, 320)}}));
  const std::string vrp = RankingKey(
      RankByCapability({{"dcm", Limit(96, 97)}, {"ismpc", Limit(319, 320)}}));
  EXPECT_EQ(capture, "dcm > ismpc");
  EXPECT_EQ(vrp, "ismpc > dcm");
}

class CompareCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("steplab_compare_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    out_ = (dir_ / "out").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `steplab ARGS`; exit status and output.
  std::pair<int, std::string> Run(std::vector<std::string> args) {
    std::vector<Job> job(1);
    job[0].argv = {STEPLAB_EXE};
    job[0].argv.insert(job[0].argv.end(), args.begin(), args.end());
    job[0].output_file = (dir_ / "output.txt").string();
    RunJobs(&job, 1, [](const Job&, int) {});
    std::stringstream text;
    text << std::ifstream(job[0].output_file).rdbuf();
    return {job[0].exit_code, text.str()};
  }
  std::pair<int, std::string> Compare(std::vector<std::string> args) {
    args.insert(args.begin(), {"compare", "--out", out_, "--jobs", "1"});
    return Run(args);
  }

  fs::path dir_;
  std::string out_;
};

TEST_F(CompareCli, BadFlagsExitTwoAndWriteNothing) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--criterion", "recovered"}, "--criterion"},
      {{"--capability-directions", "x", "sideways"},
       "--capability-directions: expected x, y or an angle"},
      {{"--max-force", "0"}, "--max-force"},
      {{"--capability-tails", "none"}, "--capability-tails"},
  };
  for (const auto& [args, message] : cases) {
    const auto [status, output] = Compare(args);
    EXPECT_EQ(status, 2) << args[0] << "\n" << output;
    EXPECT_NE(output.find(message), std::string::npos) << args[0] << "\n" << output;
    EXPECT_FALSE(fs::exists(out_)) << args[0];
  }
}

TEST_F(CompareCli, HelpNamesTheCriteria) {
  const auto [status, help] = Run({"compare", "--help"});
  EXPECT_EQ(status, 0);
  for (const char* needle : {"--criterion", "vrp_feasible", "--capability-directions", "270"})
    EXPECT_NE(help.find(needle), std::string::npos) << needle << "\n" << help;
}

}  // namespace
}  // namespace steplab::cli
