// The `steplab` commands' output directories as result sets (issue 17;
// docs/file-formats.md "Output directories", formulations/cli/result_set.h): input
// that used to be found after the work is refused with exit 2 before any of
// it, writing nothing; a run ended by SIGINT, SIGTERM or SIGKILL leaves the
// previous result as it was, no temporaries (after SIGKILL: once the next run
// on the directory has started) and no child processes; a second run on a
// directory in use is refused; a rerun replaces the whole set. No wall-clock
// assertion: states are waited for by polling, with generous timeouts.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run_steplab.h"

extern char** environ;

namespace steplab::robustness {
namespace {

namespace fs = std::filesystem;

const std::string kScenarios = STEPLAB_SOURCE_DIR "/examples/scenarios/";
const std::string kPushed = kScenarios + "seed_push_sagittal.yaml";
const std::string kLateral = kScenarios + "seed_push_lateral.yaml";
const std::string kNoPush = kScenarios + "seed_nominal.yaml";
// A step-relative push that starts after the 8 s run.
const std::string kPushAfterRun =
    std::string(STEPLAB_SOURCE_DIR) + "/tests/data/bad_inputs/simulate/push_offset_after_run.yaml";

// ---- processes ----------------------------------------------------------

// steplab started in the background, output to dir/{stdout,stderr}.txt.
pid_t Start(const std::vector<std::string>& args, const std::string& dir) {
  std::vector<std::string> argv{SteplabBinary()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c;
  for (auto& a : argv) c.push_back(a.data());
  c.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, (dir + "/stdout.txt").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, (dir + "/stderr.txt").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, c[0], &fa, nullptr, c.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

// The exit status of a started steplab (128 + N when killed by signal N).
int Wait(pid_t pid) {
  int raw = 0;
  while (waitpid(pid, &raw, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return DecodeStatus(raw);
}

// pid → parent pid and state letter, for every process in /proc.
std::map<pid_t, std::pair<pid_t, char>> ProcessTable() {
  std::map<pid_t, std::pair<pid_t, char>> table;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = Slurp(e.path().string() + "/stat");
    const size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    char state = '?';
    pid_t ppid = 0;
    rest >> state >> ppid;
    table[std::stoi(name)] = {ppid, state};
  }
  return table;
}

// Every living process descended from pid.
std::set<pid_t> Descendants(pid_t pid) {
  const auto table = ProcessTable();
  std::set<pid_t> found{pid};
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& [p, info] : table)
      if (found.count(info.first) && !found.count(p) && info.second != 'Z')
        grew = found.insert(p).second || grew;
  }
  found.erase(pid);
  return found;
}

bool Alive(pid_t pid) {
  const std::string stat = Slurp("/proc/" + std::to_string(pid) + "/stat");
  const size_t close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z';
}

// Polls until done() (every 20 ms, for at most 10 minutes: a state, not a time).
bool WaitUntil(const std::function<bool()>& done) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  while (!done()) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// ---- files --------------------------------------------------------------

// Every file under dir (relative path → content).
std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const std::string& f : FilesUnder(dir))
    if (fs::is_regular_file(f)) files[fs::relative(f, dir).string()] = Slurp(f);
  return files;
}

// What a run leaves next to or inside out: out.tmp-*, out.lock, *.tmp*.
std::vector<std::string> Temporaries(const std::string& out) {
  std::vector<std::string> found;
  const fs::path p(out);
  const std::string name = p.filename().string();
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(p.parent_path(), ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(name + ".tmp", 0) == 0 || n == name + ".lock") found.push_back(e.path().string());
  }
  for (const std::string& f : FilesUnder(out)) {
    const std::string n = fs::path(f).filename().string();
    if (n.find(".tmp") != std::string::npos || n.find(".lock") != std::string::npos)
      found.push_back(f);
  }
  return found;
}

std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "\n  " + x;
  return s;
}

// A short, complete comparison: one simulation, no search, no figures.
std::vector<std::string> SmallCompare(const std::string& out,
                                      std::vector<std::string> scenarios = {kPushed}) {
  std::vector<std::string> a{"compare"};
  a.insert(a.end(), scenarios.begin(), scenarios.end());
  a.insert(a.end(), {"--controllers", "dcm", "--plants", "physical", "--no-capability",
                     "--no-figures", "--jobs", "1", "-q", "--out", out});
  return a;
}

// A comparison with searches (children that have children), long enough to
// be interrupted while its children run.
std::vector<std::string> LongCompare(const std::string& out) {
  return {"compare", kPushed, "--controllers", "dcm", "ismpc", "--tails", "anticipative",
          "--plants", "physical", "--capability-directions", "x", "--max-force", "400",
          "--no-figures", "--jobs", "2", "-q", "--out", out};
}

std::vector<std::string> Capability(const std::string& out, const std::string& max_force) {
  return {"capability", kPushed, "--controller", "dcm", "--direction", "x", "--max-force",
          max_force, "--jobs", "2", "-q", "--out", out};
}

// ---- bad input found before the work ----------------------------------------

struct LateCase {
  const char* name;
  std::vector<std::string> args;  // {out}, {file}, {nonutf8}, {dup_a}, {dup_b} substituted
  std::vector<std::string> fragments;
};

void PrintTo(const LateCase& c, std::ostream* os) { *os << c.name; }

std::vector<std::string> Cap(std::vector<std::string> extra, const std::string& scenario = kPushed) {
  std::vector<std::string> a{"capability", scenario, "--controller", "dcm", "--direction", "x",
                             "--jobs", "1", "-q", "--out", "{out}"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::string> Cmp(std::vector<std::string> extra, const std::string& out = "{out}") {
  std::vector<std::string> a{"compare", "--jobs", "1", "-q", "--no-figures", "--out", out};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

const std::vector<LateCase>& LateCases() {
  static const std::vector<LateCase> cases = {
      {"compare_solver_nope", Cmp({"--solver", "nope"}), {"--solver", "'nope'", "pdas"}},
      {"compare_max_force_nan", Cmp({"--max-force", "nan"}), {"--max-force", "nan"}},
      {"compare_max_force_beyond_search", Cmp({"--max-force", "100000"}),
       {"--max-force", "[1, 10000] N", "100000"}},
      {"compare_capability_scenario_without_push",
       Cmp({"--capability-scenario", kNoPush}),
       {"--capability-scenario", "seed_nominal.yaml", "pushes", "at least one push"}},
      {"compare_same_stem_twice", Cmp({"{dup_a}", "{dup_b}"}),
       {"scenarios", "distinct names", "seed_push_sagittal"}},
      {"compare_non_utf8_scenario_path", Cmp({"{nonutf8}"}), {"scenario", "UTF-8", "0xFF"}},
      {"compare_out_is_a_file", Cmp({}, "{file}"), {"--out", "the file", "plain.txt"}},
      {"compare_out_under_a_file", Cmp({}, "{file}/sub"), {"--out", "under the file"}},
      {"compare_out_empty", Cmp({}, ""), {"--out", "a directory path", "''"}},
      {"compare_out_unwritable", Cmp({}, "/proc/steplab_results_test_out"),
       {"--out", "writable", "/proc/steplab_results_test_out"}},
      {"capability_max_force_1e9", Cap({"--max-force", "1e9", "--coarse-step", "1e6"}),
       {"--max-force", "(0, 1e5] N", "1000000000"}},
      {"capability_scenario_without_push", Cap({}, kNoPush),
       {"seed_nominal.yaml", "pushes", "at least one push"}},
      {"capability_solver_nope", Cap({"--solver", "nope"}), {"--solver", "'nope'"}},
      {"capability_push_after_the_run", Cap({}, kPushAfterRun),
       {"push_offset_after_run.yaml", "pushes[0].offset_s", "before the end of the run"}},
      {"compare_capability_push_after_the_run", Cmp({"--capability-scenario", kPushAfterRun}),
       {"push_offset_after_run.yaml", "pushes[0].offset_s", "before the end of the run"}},
      {"sweep_offset_after_the_run",
       {"sweep", kPushed, "--controllers", "dcm", "--forces", "0:20:20", "--directions", "0",
        "--offsets", "0.15,100", "--out", "{out}"},
       {"--offsets", "100 s", "before the end of the run"}},
      {"capability_non_utf8_scenario_path", {"capability", "{nonutf8}", "--controller", "dcm",
        "--direction", "x", "--out", "{out}"}, {"scenario", "UTF-8"}},
      {"simulate_out_empty", {"simulate", kPushed, "--controller", "dcm", "--out", ""},
       {"--out", "''"}},
      {"simulate_out_under_a_file",
       {"simulate", kPushed, "--controller", "dcm", "--out", "{file}/x/y"},
       {"--out", "under the file"}},
      {"sweep_out_under_a_file",
       {"sweep", kPushed, "--controllers", "dcm", "--forces", "0:20:20", "--directions", "0",
        "--offsets", "0.15", "--out", "{file}/x"},
       {"--out", "under the file"}},
      {"plan_out_is_a_file", {"plan", kPushed, "--out", "{file}"}, {"--out", "the file"}},
  };
  return cases;
}

class LateBadInput : public ::testing::TestWithParam<LateCase> {};

TEST_P(LateBadInput, ExitsTwoBeforeAnyWorkAndWritesNothing) {
  const LateCase& c = GetParam();
  const std::string dir = FreshDir(c.name);
  const std::string out = dir + "/out";
  const std::string file = dir + "/plain.txt";
  std::ofstream(file) << "not a directory\n";
  fs::create_directories(dir + "/a");
  fs::create_directories(dir + "/b");
  fs::copy_file(kPushed, dir + "/a/seed_push_sagittal.yaml");
  fs::copy_file(kPushed, dir + "/b/seed_push_sagittal.yaml");
  const std::string nonutf8 = dir + "/push\xff.yaml";
  fs::copy_file(kPushed, nonutf8);
  std::vector<std::string> args = c.args;
  for (auto& a : args) {
    for (const auto& [key, value] :
         std::vector<std::pair<std::string, std::string>>{{"{out}", out},
                                                          {"{file}", file},
                                                          {"{nonutf8}", nonutf8},
                                                          {"{dup_a}", dir + "/a/seed_push_sagittal.yaml"},
                                                          {"{dup_b}", dir + "/b/seed_push_sagittal.yaml"}}) {
      const size_t at = a.find(key);
      if (at != std::string::npos) a.replace(at, key.size(), value);
    }
  }
  const auto before = Snapshot(dir);
  const ProcessResult r = RunSteplab(args, dir + "/a");
  SCOPED_TRACE(std::string(c.name) + "\nstderr: " + r.err);
  EXPECT_EQ(r.exit_status, 2);
  for (const auto& f : c.fragments)
    EXPECT_NE(r.err.find(f), std::string::npos) << "expected '" << f << "' on stderr";
  EXPECT_EQ(r.err.find("filesystem error"), std::string::npos);
  EXPECT_EQ(r.err.find("terminate called"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
  // Nothing else changed either (stdout.txt and stderr.txt of this run aside).
  auto after = Snapshot(dir);
  after.erase("a/stdout.txt");
  after.erase("a/stderr.txt");
  auto expected = before;
  expected.erase("a/stdout.txt");
  expected.erase("a/stderr.txt");
  EXPECT_EQ(after.size(), expected.size());
  EXPECT_TRUE(after == expected);
  EXPECT_TRUE(Temporaries(out).empty()) << Joined(Temporaries(out));
}

INSTANTIATE_TEST_SUITE_P(Cases, LateBadInput, ::testing::ValuesIn(LateCases()),
                         [](const auto& info) { return std::string(info.param.name); });

// A directory that is not a steplab result is not replaced.
TEST(ResultSet, RefusesToReplaceAForeignDirectory) {
  const std::string dir = FreshDir("foreign");
  const std::string out = dir + "/mine";
  fs::create_directories(out);
  std::ofstream(out + "/thesis.tex") << "\\begin{document}\n";
  const ProcessResult r = RunSteplab(SmallCompare(out), dir);
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("thesis.tex"), std::string::npos) << r.err;
  EXPECT_EQ(Snapshot(out).size(), 1u);
  EXPECT_EQ(Slurp(out + "/thesis.tex"), "\\begin{document}\n");
  EXPECT_TRUE(Temporaries(out).empty()) << Joined(Temporaries(out));
}

// ---- interrupted runs ---------------------------------------------------------

enum class Command { kCompare, kCapability, kSweep };

struct InterruptCase {
  const char* name;
  Command command;
  int signal;
};

std::vector<std::string> Sweep(const std::string& out, const std::string& forces) {
  return {"sweep", kPushed, "--controllers", "dcm", "--directions", "0:360:90", "--offsets",
          "0.15", "--forces", forces, "--jobs", "2", "--no-figures", "-q", "--out", out};
}

// A short complete run of the command (the previous result).
std::vector<std::string> ShortRun(Command c, const std::string& out) {
  if (c == Command::kCompare) return SmallCompare(out);
  if (c == Command::kCapability) return Capability(out, "20");
  return Sweep(out, "0:20:20");
}

// A run with children still running when it is signalled.
std::vector<std::string> LongRun(Command c, const std::string& out) {
  if (c == Command::kCompare) return LongCompare(out);
  if (c == Command::kCapability) return Capability(out, "400");
  return Sweep(out, "0:400:10");
}

void PrintTo(const InterruptCase& c, std::ostream* os) { *os << c.name; }

class Interrupted : public ::testing::TestWithParam<InterruptCase> {};

TEST_P(Interrupted, LeavesThePreviousResultAndNoChildren) {
  const InterruptCase& c = GetParam();
  const std::string dir = FreshDir(c.name);
  const std::string out = dir + "/out";
  // The previous result: a short complete run of the same command.
  const ProcessResult first = RunSteplab(ShortRun(c.command, out), dir);
  ASSERT_EQ(first.exit_status, 0) << first.err;
  const auto previous = Snapshot(out);
  ASSERT_FALSE(previous.empty());

  // The long run, signalled while its children (and, for compare, theirs) run.
  const pid_t pid = Start(LongRun(c.command, out), dir);
  ASSERT_GT(pid, 0);
  std::set<pid_t> family;
  // compare → capability → simulate; capability → simulate; sweep → shards.
  const size_t depth_wanted = c.command == Command::kCompare ? 2 : 1;
  ASSERT_TRUE(WaitUntil([&] {
    family = Descendants(pid);
    if (family.empty()) return false;
    if (depth_wanted == 1) return true;
    for (pid_t p : family)
      if (!Descendants(p).empty()) return true;
    return false;
  }));
  family = Descendants(pid);
  ASSERT_EQ(kill(pid, c.signal), 0);
  const int status = Wait(pid);
  EXPECT_EQ(status, 128 + c.signal) << Slurp(dir + "/stderr.txt");
  if (c.signal != SIGKILL) {
    // The parent waited for its children, which waited for theirs.
    for (pid_t p : family) EXPECT_FALSE(Alive(p)) << "child " << p << " outlived steplab";
    EXPECT_TRUE(Temporaries(out).empty()) << Joined(Temporaries(out));
  } else {
    // The kernel kills the children (PR_SET_PDEATHSIG), theirs in turn.
    for (pid_t p : family)
      EXPECT_TRUE(WaitUntil([&] { return !Alive(p); })) << "child " << p << " outlived steplab";
  }
  EXPECT_TRUE(Snapshot(out) == previous) << "the previous result changed";

  if (c.signal == SIGKILL) {
    // The next run on the directory removes what the killed one left.
    const ProcessResult next = RunSteplab(ShortRun(c.command, out), dir);
    ASSERT_EQ(next.exit_status, 0) << next.err;
    EXPECT_TRUE(Temporaries(out).empty()) << Joined(Temporaries(out));
    EXPECT_TRUE(fs::exists(out + "/.steplab-result"));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Signals, Interrupted,
    ::testing::Values(InterruptCase{"compare_sigint", Command::kCompare, SIGINT},
                      InterruptCase{"compare_sigterm", Command::kCompare, SIGTERM},
                      InterruptCase{"compare_sigkill", Command::kCompare, SIGKILL},
                      InterruptCase{"capability_sigint", Command::kCapability, SIGINT},
                      InterruptCase{"capability_sigterm", Command::kCapability, SIGTERM},
                      InterruptCase{"capability_sigkill", Command::kCapability, SIGKILL},
                      InterruptCase{"sweep_sigint", Command::kSweep, SIGINT},
                      InterruptCase{"sweep_sigkill", Command::kSweep, SIGKILL}),
    [](const auto& info) { return std::string(info.param.name); });

// Ctrl-C while compare's figure script runs: the script and compare stop
// (exit 130), the previous result stays. Skipped without matplotlib.
TEST(Interrupt, CtrlCDuringTheFigureStepStopsEverything) {
  const std::string dir = FreshDir("figures");
  const std::string out = dir + "/out";
  const ProcessResult first = RunSteplab(SmallCompare(out), dir);
  ASSERT_EQ(first.exit_status, 0) << first.err;
  const auto previous = Snapshot(out);
  std::vector<std::string> args = SmallCompare(out);
  args.erase(std::find(args.begin(), args.end(), "--no-figures"));
  const pid_t pid = Start(args, dir);
  ASSERT_GT(pid, 0);
  pid_t script = 0;
  int raw = 0;
  bool exited = false;
  ASSERT_TRUE(WaitUntil([&] {
    for (pid_t p : Descendants(pid))
      if (Slurp("/proc/" + std::to_string(p) + "/cmdline").find("plot_compare.py") !=
          std::string::npos)
        script = p;
    exited = script == 0 && waitpid(pid, &raw, WNOHANG) == pid;
    return script != 0 || exited;
  }));
  if (exited) GTEST_SKIP() << "no figure script ran (matplotlib missing?)";
  ASSERT_EQ(kill(pid, SIGINT), 0);
  EXPECT_EQ(Wait(pid), 130);
  EXPECT_FALSE(Alive(script)) << "the figure script outlived steplab";
  EXPECT_TRUE(Snapshot(out) == previous) << "the previous result changed";
  EXPECT_TRUE(Temporaries(out).empty()) << Joined(Temporaries(out));
}

// ---- concurrent runs and reruns -------------------------------------------------

// The pid in DIR/.steplab-result.
std::string MarkerPid(const std::string& out) {
  const std::string m = Slurp(out + "/.steplab-result");
  const size_t at = m.find("\"pid\": ");
  if (at == std::string::npos) return "";
  return m.substr(at + 7, m.find_first_not_of("0123456789", at + 7) - (at + 7));
}

// Every run directory of a comparison: log.csv has one row per tick of its
// summary.json (the files of one run).
void ExpectConsistentRuns(const std::string& out) {
  int runs = 0;
  for (const auto& e : fs::directory_iterator(out + "/runs")) {
    if (!e.is_directory()) continue;
    ++runs;
    const std::string summary = Slurp(e.path().string() + "/summary.json");
    const size_t at = summary.find("\"ticks\": ");
    ASSERT_NE(at, std::string::npos) << e.path();
    const int ticks = std::stoi(summary.substr(at + 9));
    std::ifstream log(e.path().string() + "/log.csv");
    int lines = 0;
    for (std::string line; std::getline(log, line);) ++lines;
    EXPECT_EQ(lines, ticks + 1) << e.path();
  }
  EXPECT_GT(runs, 0);
}

// A second run on a directory a first one holds is refused (exit 2) and
// writes nothing; the first completes its set.
TEST(ResultSet, SecondRunOnTheSameDirectoryIsRefused) {
  const std::string dir = FreshDir("concurrent");
  const std::string out = dir + "/out";
  fs::create_directories(dir + "/first");
  const pid_t first = Start(LongCompare(out), dir + "/first");
  ASSERT_GT(first, 0);
  // Its children run: it holds the directory.
  ASSERT_TRUE(WaitUntil([&] { return !Descendants(first).empty(); }));
  const ProcessResult second = RunSteplab(SmallCompare(out), dir);
  EXPECT_EQ(second.exit_status, 2) << second.err;
  EXPECT_NE(second.err.find("another steplab run holds"), std::string::npos) << second.err;
  EXPECT_FALSE(fs::exists(out));
  // Not waiting for the long search: SIGTERM, then the same check again.
  ASSERT_EQ(kill(first, SIGTERM), 0);
  EXPECT_EQ(Wait(first), 143);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(Temporaries(out).empty()) << Joined(Temporaries(out));

  // Two short runs started together: each either completes or is refused;
  // the set there is one run's, whole.
  fs::create_directories(dir + "/p");
  fs::create_directories(dir + "/q");
  const pid_t p = Start(SmallCompare(out), dir + "/p");
  const pid_t q = Start(SmallCompare(out), dir + "/q");
  const int sp = Wait(p), sq = Wait(q);
  EXPECT_TRUE(sp == 0 || sp == 2) << sp;
  EXPECT_TRUE(sq == 0 || sq == 2) << sq;
  EXPECT_TRUE(sp == 0 || sq == 0);
  const std::string winner = MarkerPid(out);
  EXPECT_TRUE((sp == 0 && winner == std::to_string(p)) || (sq == 0 && winner == std::to_string(q)))
      << winner;
  ExpectConsistentRuns(out);
  EXPECT_TRUE(Temporaries(out).empty()) << Joined(Temporaries(out));
}

// A rerun with fewer scenarios replaces the set: no stale run directories.
TEST(ResultSet, RerunLeavesNoStaleRuns) {
  const std::string dir = FreshDir("rerun");
  const std::string out = dir + "/out";
  const ProcessResult two = RunSteplab(SmallCompare(out, {kPushed, kLateral}), dir);
  ASSERT_EQ(two.exit_status, 0) << two.err;
  ASSERT_TRUE(fs::exists(out + "/runs/seed_push_lateral__dcm__physical/summary.json"));
  const ProcessResult one = RunSteplab(SmallCompare(out, {kPushed}), dir);
  ASSERT_EQ(one.exit_status, 0) << one.err;
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(out + "/runs"))
    names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"seed_push_sagittal__dcm__physical",
                                          "seed_push_sagittal__dcm__physical.stderr.txt"}));
  EXPECT_EQ(Slurp(out + "/comparison.md").find("seed_push_lateral"), std::string::npos);
  ExpectConsistentRuns(out);
  EXPECT_TRUE(Temporaries(out).empty()) << Joined(Temporaries(out));
}

}  // namespace
}  // namespace steplab::robustness
