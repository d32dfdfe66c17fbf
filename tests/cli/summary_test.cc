// `steplab simulate` as a user runs it, without --solver: every controller
// defaults to `auto`, and summary.json names the back-end that answered,
// the formulation, the scenario and the steplab that made it.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/version.h"

namespace {

namespace fs = std::filesystem;

int RunSteplab(const std::string& args, std::string* output) {
  const std::string cmd = std::string(STEPLAB_EXE) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), pipe)) > 0) output->append(buf, n);
  const int raw = pclose(pipe);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

nlohmann::json Summary(const std::string& controller, const fs::path& dir) {
  const std::string scenario =
      std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/seed_push_sagittal.yaml";
  std::string output;
  const int status = RunSteplab("simulate " + scenario + " --controller " + controller +
                                    " --out " + dir.string() + " --quiet",
                                &output);
  EXPECT_EQ(status, 0) << output;
  std::ifstream in(dir / "summary.json");
  nlohmann::json j;
  if (in) in >> j;
  return j;
}

class SimulateSummary : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("steplab_summary_test_" +
                                        std::string(::testing::UnitTest::GetInstance()
                                                        ->current_test_info()
                                                        ->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SimulateSummary, IsmpcDefaultsToAutoAndNamesWhatAnswered) {
  const nlohmann::json j = Summary("ismpc", dir_ / "ismpc");
  EXPECT_EQ(j["solver"], "auto");
  EXPECT_EQ(j["formulation"], "offset");  // IS-MPC's default formulation
  EXPECT_EQ(j["tail"], "anticipative");
  ASSERT_TRUE(j["solver_backends"].is_array());
  ASSERT_FALSE(j["solver_backends"].empty());
  for (const auto& b : j["solver_backends"]) EXPECT_NE(b, "ipopt");
  EXPECT_EQ(j["scenario"]["name"], "seed_push_sagittal");
  EXPECT_NE(j["scenario"]["file"].get<std::string>().find("seed_push_sagittal.yaml"),
            std::string::npos);
  EXPECT_EQ(j["steplab"]["version"], steplab::cli::SteplabVersion());
  const std::string commit = steplab::cli::SteplabGitCommit();
  if (commit.empty()) {
    EXPECT_TRUE(j["steplab"]["git_commit"].is_null());
  } else {
    EXPECT_EQ(j["steplab"]["git_commit"], commit);
  }
  EXPECT_EQ(j["qp_failures"], 0);
  EXPECT_EQ(j["recovered"], true);  // the seed's sagittal push, as with Ipopt
}

TEST_F(SimulateSummary, DcmDefaultsToAuto) {
  const nlohmann::json j = Summary("dcm", dir_ / "dcm");
  EXPECT_EQ(j["solver"], "auto");
  EXPECT_EQ(j["formulation"], "step_adapter");
  EXPECT_EQ(j["solver_backends"], nlohmann::json::array({"dense"}));  // 5 variables
  EXPECT_EQ(j["qp_failures"], 0);
}

}  // namespace
