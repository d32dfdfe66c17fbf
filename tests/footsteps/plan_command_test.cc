// `steplab plan` end to end: files, exit statuses, the methods.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

const std::string kSteplab = std::string(STEPLAB_BINARY_DIR) + "/formulations/cli/steplab";
const std::string kSeed = std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/seed_nominal.yaml";

int RunSteplab(const std::string& args) {
  const int status = std::system((kSteplab + " " + args + " 2>/dev/null").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("steplab_plan_test_" + name);
  fs::remove_all(d);
  return d;
}

TEST(PlanCommand, WritesThePlanAndItsSummaryForEachMethod) {
  for (const std::string method : {"greedy", "ceres", "ipopt"}) {
    const fs::path out = TempDir(method);
    ASSERT_EQ(
        RunSteplab("plan " + kSeed + " --timing " + method + " --out " + out.string() + " -q"), 0);
    const std::string csv = Read(out / "plan.csv");
    EXPECT_EQ(csv.rfind("index,foot,x,y,theta,t_impact\n", 0), 0u);
    int lines = 0;
    for (char c : csv) lines += c == '\n';
    EXPECT_EQ(lines, 1 + 11);  // header + the initial feet + 9 steps
    EXPECT_NE(csv.find("\n1,L,0,0.1,0,0.4\n"), std::string::npos) << csv;
    const auto json = nlohmann::json::parse(Read(out / "plan.json"));
    EXPECT_EQ(json["method"], method);
    EXPECT_LE(json["cost"].get<double>(), json["greedy_cost"].get<double>() + 1e-12);
    EXPECT_LE(json["largest_constraint_violation"].get<double>(), 1e-9);
    EXPECT_GE(json["solve_time_s"].get<double>(), 0.0);
    fs::remove_all(out);
  }
}

TEST(PlanCommand, InfeasibleSettingsExitTwoAndWriteNothing) {
  const fs::path dir = TempDir("bad");
  fs::create_directories(dir);
  const fs::path scenario = dir / "bad.yaml";
  std::ofstream(scenario) << "robot: {preset: hrp4_seed}\n"
                          << "walk: {start: [0, 0, 0], goal: [2, 0, 0], steps: 9}\n"
                          << "planner: {d_max: 0.05}\n"
                          << "timing: {duration_s: 8.0}\n";
  const fs::path out = dir / "out";
  EXPECT_EQ(RunSteplab("plan " + scenario.string() + " --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(RunSteplab("plan " + kSeed + " --timing newton --out " + out.string()), 2);
  EXPECT_NE(RunSteplab("plan " + kSeed), 0);  // --out is required
  fs::remove_all(dir);
}

}  // namespace
