// Runs the built steplab executable: bad input exits with status 2, says
// what is wrong, and writes nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string output;  // stdout and stderr
};

Result RunSteplab(const std::string& args) {
  const std::string cmd = std::string(STEPLAB_EXE) + " " + args + " 2>&1";
  Result r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), pipe)) > 0) r.output.append(buf, n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

class SteplabCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("steplab_cli_test_" + std::string(::testing::UnitTest::GetInstance()
                                                  ->current_test_info()
                                                  ->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    out_ = (dir_ / "out").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string Example(const std::string& name) {
    return std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/" + name;
  }
  bool OutputWritten() const { return fs::exists(out_) && !fs::is_empty(out_); }

  fs::path dir_;
  std::string out_;
};

TEST_F(SteplabCli, BrokenScenarioExitsTwoAndWritesNothing) {
  std::ifstream in(Example("seed_push_sagittal.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("step: 6");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 7, "step: 40");
  const std::string file = Write("broken.yaml", text);
  const Result r = RunSteplab("simulate " + file + " --controller dcm --out " + out_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(file + ": pushes[0].step: expected a footstep of the walk"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(OutputWritten());
}

TEST_F(SteplabCli, BadValuesAndFlagsExitTwo) {
  const std::string nan_mass = Write("nan.yaml",
                                     "robot: {preset: hrp4_seed, mass_kg: .nan}\n"
                                     "walk: {start: [0, 0, 0], goal: [1, 0, 0], steps: 4}\n"
                                     "timing: {duration_s: 5}\n");
  const std::string cases[][2] = {
      {"simulate " + nan_mass + " --controller dcm", "robot.mass_kg: expected"},
      {"simulate /nonexistent.yaml --controller dcm", "cannot open the scenario file"},
      {"simulate " + Example("seed_nominal.yaml") + " --controller no_such_controller",
       "--controller: expected"},
      {"simulate " + Example("seed_nominal.yaml") + " --controller dcm --push-direction up",
       "--push-direction: expected x, y or an angle"},
      {"simulate " + Example("seed_nominal.yaml") + " --controller dcm --push-force -5",
       "--push-force: expected"},
      {"simulate " + Example("seed_nominal.yaml") + " --controller dcm --plant real",
       "--plant"},
      {"simulate " + Example("seed_nominal.yaml") + " --controller dcm --no-such-flag",
       "no-such-flag"},
      {"simulate " + Example("seed_nominal.yaml") + " --controller dcm --push-offset abc",
       "push-offset"},
  };
  for (const auto& c : cases) {
    const Result r = RunSteplab(c[0] + " --out " + out_);
    EXPECT_EQ(r.status, 2) << c[0] << "\n" << r.output;
    EXPECT_NE(r.output.find(c[1]), std::string::npos) << c[0] << "\n" << r.output;
    EXPECT_FALSE(OutputWritten()) << c[0];
  }
  EXPECT_EQ(RunSteplab("").status, 2);  // a subcommand is required
}

TEST_F(SteplabCli, HelpExplainsEveryOptionWithItsUnit) {
  const Result top = RunSteplab("--help");
  EXPECT_EQ(top.status, 0);
  EXPECT_NE(top.output.find("simulate"), std::string::npos);
  const Result sim = RunSteplab("simulate --help");
  EXPECT_EQ(sim.status, 0);
  for (const char* needle :
       {"--push-force FLOAT          Push force magnitude on the CoM [N]", "--push-offset",
        "--push-duration FLOAT       Push duration [s]", "--horizon FLOAT             "
        "IS-MPC control horizon T_c [s]", "[degrees]", "--out", "--quiet"}) {
    EXPECT_NE(sim.output.find(needle), std::string::npos) << needle << "\n" << sim.output;
  }
}

}  // namespace
