// The `steplab` command at its input boundary (issue 10): every bad flag,
// scenario, or data file ends the process with exit status 2, a message on
// stderr naming the file or flag, the key and what was expected, and no
// output files (the --out directory is absent or empty afterwards). The
// binary under test is ${STEPLAB_BINARY_DIR}/formulations/cli/steplab.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <ostream>
#include <string>
#include <vector>

#include "bad_input_files.h"
#include "run_steplab.h"

namespace steplab::robustness {
namespace {

const std::string kScenario = STEPLAB_SOURCE_DIR "/examples/scenarios/seed_push_sagittal.yaml";

// Replaces {scenario} and {out} in args.
std::vector<std::string> Expand(std::vector<std::string> args, const std::string& scenario,
                                const std::string& out) {
  for (auto& a : args) {
    if (a == "{scenario}") a = scenario;
    if (a == "{out}") a = out;
  }
  return args;
}

// The checks every rejected invocation must pass.
void ExpectRejected(const std::vector<std::string>& args, const std::string& dir,
                    const std::string& out, const std::vector<std::string>& fragments) {
  const ProcessResult r = RunSteplab(args, dir);
  std::string cmd;
  for (const auto& a : args) cmd += " " + a;
  SCOPED_TRACE("steplab" + cmd + "\nstderr: " + r.err);
  EXPECT_EQ(r.exit_status, 2);
  for (const auto& f : fragments)
    EXPECT_NE(r.err.find(f), std::string::npos) << "expected '" << f << "' on stderr";
  EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos);
  EXPECT_EQ(r.err.find("runtime error"), std::string::npos);
  EXPECT_EQ(r.err.find("terminate called"), std::string::npos);
  const std::vector<std::string> written = FilesUnder(out);
  EXPECT_TRUE(written.empty()) << "wrote " << written.size() << " file(s), e.g. " << written[0];
}

TEST(SteplabBinary, Exists) {
  ASSERT_TRUE(std::filesystem::exists(SteplabBinary())) << SteplabBinary();
}

// `steplab --version`: the CMake project version (and the git commit when
// configured from a checkout), exit status 0, on stdout.
TEST(SteplabBinary, VersionPrintsTheProjectVersion) {
  const std::string dir = FreshDir("version");
  const ProcessResult r = RunSteplab({"--version"}, dir);
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("steplab ", 0), 0u) << r.out;
  ASSERT_GT(r.out.size(), 9u) << r.out;
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(r.out[8]))) << r.out;  // "steplab 0.1.0"
  EXPECT_EQ(r.out.find("unknown"), std::string::npos) << r.out;
}

// ---- flags -----------------------------------------------------------------

struct FlagCase {
  const char* name;
  std::vector<std::string> args;  // {scenario}, {out} substituted
  std::vector<std::string> fragments;
};

std::vector<std::string> Simulate(std::vector<std::string> extra) {
  std::vector<std::string> a = {"simulate", "{scenario}", "--out", "{out}", "--quiet"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

void PrintTo(const FlagCase& c, std::ostream* os) { *os << c.name; }

const std::vector<FlagCase>& FlagCases() {
  static const std::vector<FlagCase> cases = {
      {"plant_foo", Simulate({"--controller", "dcm", "--plant", "foo"}), {"--plant", "foo"}},
      {"push_direction_up", Simulate({"--controller", "dcm", "--push-direction", "up"}),
       {"--push-direction", "x, y or an angle in degrees", "'up'"}},
      {"push_direction_nan", Simulate({"--controller", "dcm", "--push-direction", "nan"}),
       {"--push-direction", "'nan'"}},
      {"push_direction_trailing", Simulate({"--controller", "dcm", "--push-direction", "45deg"}),
       {"--push-direction", "'45deg'"}},
      {"solver_nope", Simulate({"--controller", "dcm", "--solver", "nope"}),
       {"--solver", "nope"}},
      {"push_force_negative", Simulate({"--controller", "dcm", "--push-force", "-5"}),
       {"--push-force", "a force magnitude in [0, 100000] N", "-5"}},
      {"push_force_inf", Simulate({"--controller", "dcm", "--push-force", "inf"}),
       {"--push-force"}},
      {"push_force_nan", Simulate({"--controller", "dcm", "--push-force", "nan"}),
       {"--push-force"}},
      {"push_force_word", Simulate({"--controller", "dcm", "--push-force", "strong"}),
       {"--push-force", "strong"}},
      {"push_step_outside_walk", Simulate({"--controller", "dcm", "--push-step", "12"}),
       {"--push-step", "[2, 10]", "12"}},
      {"push_step_initial_foot", Simulate({"--controller", "dcm", "--push-step", "1"}),
       {"--push-step", "got 1"}},
      {"push_offset_negative", Simulate({"--controller", "dcm", "--push-offset", "-0.1"}),
       {"--push-offset", "[0, 100]", "-0.1"}},
      {"push_duration_zero", Simulate({"--controller", "dcm", "--push-duration", "0"}),
       {"--push-duration", "(0, 100]"}},
      {"push_duration_nan", Simulate({"--controller", "dcm", "--push-duration", "nan"}),
       {"--push-duration"}},
      // The YAML's range (0, 100] s, shared by flag and file.
      {"push_duration_huge", Simulate({"--controller", "dcm", "--push-duration", "1e9"}),
       {"--push-duration", "(0, 100]", "1000000000"}},
      // In range, but the push would start after the 8 s run: never applied.
      {"push_offset_after_run", Simulate({"--controller", "dcm", "--push-offset", "100"}),
       {"--push-offset", "expected a push that starts before the end of the run at t = 8 s"}},
      {"push_step_offset_after_run",
       Simulate({"--controller", "dcm", "--push-step", "10", "--push-offset", "7.5"}),
       {"--push-offset", "before the end of the run"}},
      // A scenario without an end: refused at the 1 MiB cap, not read into memory.
      {"scenario_dev_zero",
       {"simulate", "/dev/zero", "--controller", "dcm", "--out", "{out}"},
       {"/dev/zero", "expected a scenario file of at most 1048576 bytes"}},
      {"controller_nope", Simulate({"--controller", "nope"}), {"--controller", "nope"}},
      {"tail_sideways", Simulate({"--controller", "dcm", "--tail", "sideways"}),
       {"--tail", "sideways"}},
      {"tail_with_dcm", Simulate({"--controller", "dcm", "--tail", "periodic"}),
       {"--tail", "IS-MPC"}},
      {"unknown_flag", Simulate({"--controller", "dcm", "--frobnicate"}), {"frobnicate"}},
      {"missing_out", {"simulate", "{scenario}", "--controller", "dcm"}, {"--out"}},
      {"missing_scenario_file",
       {"simulate", STEPLAB_SOURCE_DIR "/no_such_scenario.yaml", "--controller", "dcm", "--out",
        "{out}"},
       {"no_such_scenario.yaml"}},
      {"unknown_subcommand", {"simulat", "{scenario}"}, {"simulat"}},
  };
  return cases;
}

class BadFlag : public testing::TestWithParam<FlagCase> {};

TEST_P(BadFlag, ExitsWithStatus2AndWritesNothing) {
  const std::string dir = FreshDir(GetParam().name);
  const std::string out = dir + "/out";
  ExpectRejected(Expand(GetParam().args, kScenario, out), dir, out, GetParam().fragments);
}

INSTANTIATE_TEST_SUITE_P(Table, BadFlag, testing::ValuesIn(FlagCases()),
                         [](const auto& info) { return std::string(info.param.name); });

// The largest flag force in any direction is inside the file's range too
// (the magnitude cap is shared; the components' norm may round above 1e5).
TEST(PushRanges, TheLargestFlagForceIsAcceptedInEveryDirection) {
  for (const char* direction : {"x", "45", "123.4", "300"}) {
    SCOPED_TRACE(direction);
    const std::string dir = FreshDir(std::string("max_force_") + direction);
    // Rejected for the push offset, checked after the force: the run never starts.
    const ProcessResult r =
        RunSteplab({"simulate", kScenario, "--controller", "dcm", "--out", dir + "/out", "--quiet",
                    "--push-force", "100000", "--push-direction", direction, "--push-offset",
                    "100"},
                   dir);
    EXPECT_EQ(r.exit_status, 2) << r.err;
    EXPECT_EQ(r.err.find("force"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--push-offset"), std::string::npos) << r.err;
  }
}

TEST(BadOut, AFileWhereTheOutputDirectoryShouldBe) {
  const std::string dir = FreshDir("out_is_a_file");
  const std::string out = dir + "/out";
  { std::ofstream(out) << "not a directory\n"; }
  const ProcessResult r =
      RunSteplab({"simulate", kScenario, "--controller", "dcm", "--out", out, "--quiet"}, dir);
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(out), "not a directory\n");  // untouched
}

// ---- scenario files --------------------------------------------------------

// Every broken scenario of tests/data/bad_inputs/scenario/, through the CLI.
class BadScenarioFile : public testing::TestWithParam<std::string> {};

TEST_P(BadScenarioFile, ExitsWithStatus2AndWritesNothing) {
  const std::string dir = FreshDir(FileName(GetParam()));
  const std::string out = dir + "/out";
  std::vector<std::string> fragments = ExpectedFragments(GetParam());
  fragments.push_back(GetParam());  // the message names the file
  ExpectRejected({"simulate", GetParam(), "--controller", "dcm", "--out", out}, dir, out,
                 fragments);
}

// Files the loader accepts but `simulate` must reject (controller and planner
// sections, pushes resolved against the plan). "# args: ..." gives the flags.
class BadSimulateFile : public testing::TestWithParam<std::string> {};

std::vector<std::string> ArgsLine(const std::string& path) {
  std::istringstream lines(ReadText(path));
  std::string line;
  std::vector<std::string> args;
  while (std::getline(lines, line)) {
    if (line.rfind("# args:", 0) != 0) continue;
    std::istringstream words(line.substr(7));
    std::string w;
    while (words >> w) args.push_back(w);
  }
  return args;
}

TEST_P(BadSimulateFile, ExitsWithStatus2AndWritesNothing) {
  const std::string dir = FreshDir(FileName(GetParam()));
  const std::string out = dir + "/out";
  std::vector<std::string> args = {"simulate", GetParam(), "--out", out, "--quiet"};
  for (const auto& a : ArgsLine(GetParam())) args.push_back(a);
  std::vector<std::string> fragments = ExpectedFragments(GetParam());
  ExpectRejected(args, dir, out, fragments);
}

std::string ParamName(const testing::TestParamInfo<std::string>& info) {
  std::string name = FileName(info.param);
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Files, BadScenarioFile,
                         testing::ValuesIn(BadInputFiles("scenario", ".yaml")), ParamName);
INSTANTIATE_TEST_SUITE_P(Files, BadSimulateFile,
                         testing::ValuesIn(BadInputFiles("simulate", ".yaml")), ParamName);

}  // namespace
}  // namespace steplab::robustness
