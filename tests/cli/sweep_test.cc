// `steplab sweep` and `steplab sweep-merge` as a user runs them: the same
// grid gives byte-identical rows in one process, in local worker processes,
// as shards merged by hand and under mpirun; the capability map follows from
// the rows; bad flags and bad merges exit 2 and write nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../export/run_steplab.h"

namespace {

namespace fs = std::filesystem;

using steplab::test::Result;

// Any shell command (mpirun ...), its output through a file.
Result Shell(const std::string& cmd, const fs::path& log) {
  Result r;
  const int raw = std::system((cmd + " > '" + log.string() + "' 2>&1").c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(log);
  r.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return r;
}

Result Steplab(const std::string& args) { return steplab::test::RunSteplab(args); }

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!text.empty() && text.back() == sep && sep == ',') parts.push_back("");
  return parts;
}

// A CSV file as rows of named fields.
std::vector<std::map<std::string, std::string>> ReadCsv(const fs::path& p) {
  const std::vector<std::string> lines = Split(Read(p), '\n');
  std::vector<std::map<std::string, std::string>> rows;
  if (lines.empty()) return rows;
  const std::vector<std::string> header = Split(lines[0], ',');
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = Split(lines[i], ',');
    std::map<std::string, std::string> row;
    for (size_t k = 0; k < header.size() && k < f.size(); ++k) row[header[k]] = f[k];
    rows.push_back(row);
  }
  return rows;
}

std::string Scenario() { return steplab::test::Scenario("seed_push_sagittal.yaml"); }

const char* kCriteria[] = {"capture", "vrp_feasible", "reachable", "recovered_strict"};

bool SanitizerBuild() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#endif
#endif
  return false;
}

class SteplabSweep : public ::testing::Test {
 protected:
  // One directory per test and process: ctest runs the tests of this suite
  // in parallel processes, so none may remove another's files.
  static fs::path Root() {
    return fs::temp_directory_path() /
           ("steplab_sweep_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
  }
  void SetUp() override {
    fs::remove_all(Root());
    fs::create_directories(Root());
  }
  void TearDown() override { fs::remove_all(Root()); }
  fs::path Dir(const std::string& name) const { return Root() / name; }
};

// The DCM grid of the brief: 36 directions x 5 offsets x 1 force.
const std::string kSmallGrid =
    " --controllers dcm --directions 0:360:10 --offsets 0.15:0.43:0.07 --forces 120"
    " --no-figures --quiet";

TEST_F(SteplabSweep, SameRowsLocallyAsShardsAndUnderMpi) {
  const fs::path local = Dir("local"), merged = Dir("merged"), mpi = Dir("mpi");
  const Result a = Steplab("sweep " + Scenario() + kSmallGrid + " --jobs 2 --out " +
                           local.string());
  ASSERT_EQ(a.status, 0) << a.output;
  const std::string rows = Read(local / "sweep.csv");
  EXPECT_EQ(Split(rows, '\n').size(), 1u + 36 * 5) << rows;
  EXPECT_TRUE(fs::exists(local / "shards/1/shard.json"));

  // Three shards by hand (another partition than --jobs 2), merged.
  std::string shard_dirs;
  for (int i = 0; i < 3; ++i) {
    const fs::path d = Dir("shard" + std::to_string(i));
    const Result s = Steplab("sweep " + Scenario() + kSmallGrid + " --shard " +
                             std::to_string(i) + "/3 --out " + d.string());
    ASSERT_EQ(s.status, 0) << s.output;
    shard_dirs += " " + d.string();
  }
  const Result m = Steplab("sweep-merge " + merged.string() + shard_dirs + " --no-figures");
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_EQ(Read(merged / "sweep.csv"), rows);
  EXPECT_EQ(Read(merged / "capability_map.csv"), Read(local / "capability_map.csv"));

  // mpirun -n 2.
  const Result help = Steplab("sweep --help");
  if (help.output.find("MPI: built in") == std::string::npos) {
    GTEST_SKIP() << "steplab built without MPI";
  }
  if (Shell("command -v mpirun", Dir("which.txt")).status != 0) {
    GTEST_SKIP() << "no mpirun on PATH";
  }
  // Root needs OpenMPI's consent; 2 ranks on fewer cores need --oversubscribe;
  // OpenMPI's own allocations would trip LeakSanitizer in a sanitizer build.
  const std::string env = std::string("env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1") +
                          (SanitizerBuild() ? " ASAN_OPTIONS=detect_leaks=0" : "");
  const Result c = Shell(env + " mpirun --oversubscribe -n 2 " + STEPLAB_EXE + " sweep " +
                         Scenario() + kSmallGrid + " --out " + mpi.string(),
                         Dir("mpirun.txt"));
  ASSERT_EQ(c.status, 0) << c.output;
  EXPECT_EQ(Read(mpi / "sweep.csv"), rows);
  EXPECT_FALSE(fs::exists(mpi / "shards"));
}

// The map from the rows, recomputed here: per grid point but force and per
// criterion, the largest force up to which all passed, the first failure,
// and whether a larger force passed again.
TEST_F(SteplabSweep, CapabilityMapFollowsFromTheRows) {
  const fs::path out = Dir("out");
  const Result r = Steplab("sweep " + Scenario() +
                           " --controllers dcm --directions 0,90,180,270 --offsets 0.15"
                           " --forces 0:300:60 --jobs 2 --no-figures --quiet --out " +
                           out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = ReadCsv(out / "sweep.csv");
  const auto map = ReadCsv(out / "capability_map.csv");
  ASSERT_EQ(rows.size(), 4u * 6);
  ASSERT_EQ(map.size(), 4u * 4);
  int passes = 0, fails = 0;
  size_t m = 0;
  for (size_t g = 0; g < 4; ++g) {
    for (const char* c : kCriteria) {
      std::string max_pass, first_fail;
      bool non_monotone = false;
      for (size_t k = 0; k < 6; ++k) {
        const auto& row = rows[g * 6 + k];
        EXPECT_EQ(row.at("run"), std::to_string(g * 6 + k));
        EXPECT_EQ(row.at("direction_deg"), map[m].at("direction_deg"));
        const bool pass = row.at(c) == "1";
        (pass ? passes : fails) += 1;
        if (pass && first_fail.empty()) max_pass = row.at("force_n");
        if (!pass && first_fail.empty()) first_fail = row.at("force_n");
        if (pass && !first_fail.empty()) non_monotone = true;
      }
      EXPECT_EQ(map[m].at("criterion"), c);
      EXPECT_EQ(map[m].at("max_passing_force_n"), max_pass) << g << " " << c;
      EXPECT_EQ(map[m].at("first_failing_force_n"), first_fail) << g << " " << c;
      EXPECT_EQ(map[m].at("non_monotone"), non_monotone ? "1" : "0") << g << " " << c;
      ++m;
    }
  }
  // 0 N passes and 300 N (≈3x the seed's push) fails somewhere: the map is not trivial.
  EXPECT_GT(passes, 0);
  EXPECT_GT(fails, 0);
  // No timing in sweep.csv; it is in sweep_timing.csv, one row per run.
  EXPECT_EQ(Read(out / "sweep.csv").find("wall"), std::string::npos);
  EXPECT_EQ(ReadCsv(out / "sweep_timing.csv").size(), rows.size());
}

TEST_F(SteplabSweep, BadFlagsExitTwoAndWriteNothing) {
  // A one-run grid unless the case sets the axis itself.
  auto command = [](const std::string& flags, const fs::path& out) {
    std::string c = "sweep " + Scenario() + " --no-figures --out " + out.string() + " " + flags;
    for (const char* axis : {"--controllers dcm", "--forces 0", "--offsets 0.15", "--directions 0"}) {
      const std::string name = std::string(axis).substr(0, std::string(axis).find(' '));
      if (flags.find(name) == std::string::npos) c += std::string(" ") + axis;
    }
    return c;
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--set robot.d_ay_m=0.05,abc", "robot.d_ay_m: expected a number"},
      {"--set robot.d_ay_m=-1", "robot.d_ay_m: expected"},
      {"--set robot.no_such_key=1", "robot.no_such_key"},
      {"--set robot.t_min_s=0.9", "robot.t_min_s: expected a value <= robot.t_max_s"},
      {"--set robot=1", "--set: expected a scalar key"},
      {"--set robot.d_ay_m", "--set: expected KEY=V1,V2"},
      {"--set pushes[3].duration_s=0.1", "--set: expected a list pushes with an element [3]"},
      {"--shard 2/2", "--shard: expected I/N"},
      {"--shard 1", "--shard: expected I/N"},
      {"--shard 0/2 --jobs 2", "excludes"},
      {"--jobs 0", "--jobs"},
      {"--directions 0:90:0", "--directions: expected a range START:STOP:STEP with STEP > 0"},
      {"--forces -10", "--forces: expected values in [0, 100000] N"},
      {"--offsets 0.1,x", "--offsets: expected a list V1,V2,... or a range"},
      {"--controllers dcm,nope", "--controllers: expected a comma-separated list of"},
      {"--tails nope", "--tails: expected a comma-separated list of"},
      {"--plants real", "--plants: expected a comma-separated list of ideal|physical"},
  };
  for (const auto& [flags, message] : cases) {
    const fs::path out = Dir("out");
    const Result r = Steplab(command(flags, out));
    EXPECT_EQ(r.status, 2) << flags << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << flags << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << flags;
  }
}

TEST_F(SteplabSweep, MergeRefusesIncompleteMismatchedOrRepeatedShards) {
  const std::string grid = " --controllers dcm --offsets 0.15 --forces 0 --quiet --directions ";
  const fs::path a0 = Dir("a0"), a1 = Dir("a1"), b1 = Dir("b1"), out = Dir("out");
  for (const auto& [dir, args] : std::vector<std::pair<fs::path, std::string>>{
           {a0, "0,90,180 --shard 0/2"}, {a1, "0,90,180 --shard 1/2"},
           {b1, "0,90,270 --shard 1/2"}}) {
    const Result r = Steplab("sweep " + Scenario() + grid + args + " --out " + dir.string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {a0.string(), "shard(s) 1 of 2 missing"},
      {a0.string() + " " + b1.string(), "fingerprint"},
      {a0.string() + " " + a0.string(), "given twice"},
      {Dir("nowhere").string(), "no shard.json"},
  };
  for (const auto& [dirs, message] : cases) {
    const Result r = Steplab("sweep-merge " + out.string() + " " + dirs + " --no-figures");
    EXPECT_EQ(r.status, 2) << dirs << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << dirs << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << dirs;
  }
  // A shard with a row removed (an unfinished or edited shard).
  std::string rows = Read(a1 / "rows.csv");
  rows = rows.substr(0, rows.rfind('\n', rows.size() - 2) + 1);
  std::ofstream(a1 / "rows.csv", std::ios::binary) << rows;
  const Result r = Steplab("sweep-merge " + out.string() + " " + a0.string() + " " +
                           a1.string() + " --no-figures");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("expected 1"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(SteplabSweep, HelpGivesUnits) {
  const Result r = Steplab("sweep --help");
  EXPECT_EQ(r.status, 0);
  for (const char* unit : {"[degrees]", "[s]", "[N]", "MPI:"}) {
    EXPECT_NE(r.output.find(unit), std::string::npos) << unit << "\n" << r.output;
  }
}

}  // namespace
