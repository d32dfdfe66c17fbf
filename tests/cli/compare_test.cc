// `steplab compare`: the rankings it generates from the capability searches
// (on hand-made search results), and bad flags exit 2 before any output.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../../formulations/cli/capability_search.h"
#include "../export/run_steplab.h"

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
  const CapabilityRanking r =
      RankByCapability({{"ismpc", Limit(319, 320)}, {"dcm", Limit(400, std::nullopt)}});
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
  const std::string capture =
      RankingKey(RankByCapability({{"dcm", Limit(400, std::nullopt)}, {"ismpc", Limit(319, 320)}}));
  const std::string vrp =
      RankingKey(RankByCapability({{"dcm", Limit(96, 97)}, {"ismpc", Limit(319, 320)}}));
  EXPECT_EQ(capture, "dcm > ismpc");
  EXPECT_EQ(vrp, "ismpc > dcm");
}

// `steplab compare FLAGS --out DIR` for each bad flag: exit 2, the flag
// named, DIR not created.
TEST(CompareCli, BadFlagsExitTwoAndWriteNothing) {
  const fs::path out = fs::temp_directory_path() / "steplab_compare_test_bad_flags";
  fs::remove_all(out);
  const std::string cases[][2] = {
      {"--criterion recovered", "--criterion"},
      {"--capability-directions x sideways", "--capability-directions: expected x, y or an angle"},
      {"--max-force 0", "--max-force"},
      {"--capability-tails none", "--capability-tails"},
  };
  for (const auto& c : cases) {
    const test::Result r = test::RunSteplab("compare --jobs 1 --out " + out.string() + " " + c[0]);
    EXPECT_EQ(r.status, 2) << c[0] << "\n" << r.output;
    EXPECT_NE(r.output.find(c[1]), std::string::npos) << c[0] << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << c[0];
  }
  fs::remove_all(out);
}

std::string ReadText(const fs::path& p) {
  std::stringstream text;
  text << std::ifstream(p).rdbuf();
  return text.str();
}

// A small comparison (one scenario, physical plant, one push direction up to
// 20 N): every criterion has its column in both tables and its ranking line;
// --criterion keeps one.
TEST(CompareCli, TablesAndRankingsHaveEveryCriterion) {
  const fs::path out = fs::temp_directory_path() / "steplab_compare_test_small";
  fs::remove_all(out);
  const std::string run =
      "compare seed_push_sagittal.yaml --controllers dcm ismpc --tails anticipative "
      "--plants physical --capability-directions x --max-force 20 --no-figures --jobs 1 -q "
      "--out " +
      out.string();
  const test::Result all = test::RunSteplab(run);
  ASSERT_EQ(all.status, 0) << all.output;
  const std::string md = ReadText(out / "comparison.md");
  EXPECT_NE(md.find("| plant | capture | vrp_feasible | reachable | strict | max ZMP"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| capture [N] | vrp_feasible [N] | seed report [N] (VRP in the polygon) | "
                    "reachable [N] | strict [N] |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| dcm | – | x |"), std::string::npos) << md;
  const size_t rankings = md.find("## Rankings");
  ASSERT_NE(rankings, std::string::npos) << md;
  for (const char* c : {"capture", "vrp_feasible", "reachable", "recovered_strict"})
    EXPECT_NE(md.find(std::string("  - ") + c + ": ", rankings), std::string::npos) << c;

  fs::remove_all(out);
  const test::Result one = test::RunSteplab(run + " --criterion reachable");
  ASSERT_EQ(one.status, 0) << one.output;
  const std::string md1 = ReadText(out / "comparison.md");
  EXPECT_NE(md1.find("| plant | reachable | max ZMP"), std::string::npos) << md1;
  EXPECT_NE(md1.find("| direction | reachable [N] | seed report"), std::string::npos) << md1;
  EXPECT_EQ(md1.find("vrp_feasible |"), std::string::npos) << md1;
  EXPECT_EQ(md1.find("  - capture: "), std::string::npos) << md1;
  fs::remove_all(out);
}

TEST(CompareCli, HelpNamesTheCriteria) {
  const test::Result r = test::RunSteplab("compare --help");
  EXPECT_EQ(r.status, 0);
  for (const char* needle : {"--criterion", "vrp_feasible", "--capability-directions", "270"})
    EXPECT_NE(r.output.find(needle), std::string::npos) << needle << "\n" << r.output;
}

}  // namespace
}  // namespace steplab::cli
