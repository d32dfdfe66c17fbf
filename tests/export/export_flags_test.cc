// `steplab export-qp` checks every flag before it runs or writes anything:
// bad input exits with status 2, names the flag, and leaves --out absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "run_steplab.h"

namespace {

namespace fs = std::filesystem;
using steplab::test::RunSteplab;
using steplab::test::Scenario;

class ExportFlags : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("steplab_export_flags_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    out_ = (dir_ / "out").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string out_;
};

TEST_F(ExportFlags, BadInputExitsTwoAndWritesNothing) {
  const std::string sagittal = Scenario("seed_push_sagittal.yaml");  // 800 ticks
  struct Case {
    std::string args, must_mention;
  };
  const std::vector<Case> cases = {
      {"--controller ismpc --ticks 5:3", "--ticks"},             // A > B
      {"--controller ismpc --ticks 10:800", "--ticks"},          // B beyond the run
      {"--controller ismpc --ticks 3", "--ticks"},               // not A:B
      {"--controller ismpc --ticks=-1:4", "--ticks"},            // negative
      {"--controller ismpc --ticks a:b", "--ticks"},             // not integers
      {"--controller dcm --tail periodic --ticks 0:5", "--tail"},  // IS-MPC flag with dcm
      {"--controller dcm --solver nosuch --ticks 0:5", "--solver"},
      {"--controller ismpc --solver nosuch --ticks 0:5", "--solver"},
      {"--controller pid --ticks 0:5", "--controller"},
      {"--controller ismpc --tail zigzag --ticks 0:5", "--tail"},
      {"--controller ismpc --horizon 0.015 --ticks 0:5", "horizon"},  // not a multiple of δ
      {"--controller ismpc --preview 1.0 --ticks 0:5", "preview"},    // T_p < T_c
      {"--controller ismpc --qp wholebody --ticks 0:5", "--qp"},      // the LIP has none
      {"--controller ismpc --qp nosuch --ticks 0:5", "--qp"},
  };
  for (const Case& c : cases) {
    const auto r = RunSteplab("export-qp " + sagittal + " " + c.args + " --out " + out_);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.must_mention), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out_)) << c.args;
  }
}

TEST_F(ExportFlags, OutMustNotBeAFile) {
  const std::string file = (dir_ / "a_file").string();
  std::ofstream(file) << "x";
  const auto r = RunSteplab("export-qp " + Scenario("seed_nominal.yaml") +
                            " --controller dcm --ticks 0:5 --out " + file);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
}

TEST_F(ExportFlags, MissingScenarioExitsTwo) {
  const auto r = RunSteplab("export-qp /nonexistent.yaml --controller dcm --ticks 0:5 --out " +
                            out_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(fs::exists(out_));
}

}  // namespace
