// Determinism (issue 10): the same scenario run twice gives identical
// outputs apart from the timing measurements — log.csv without its timing
// columns, footsteps.csv, summary.json without its timing fields — whether the
// runs go one after the other or at the same time.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "run_steplab.h"

namespace steplab::robustness {
namespace {

const std::string kSagittal = STEPLAB_SOURCE_DIR "/examples/scenarios/seed_push_sagittal.yaml";
const std::string kLateral = STEPLAB_SOURCE_DIR "/examples/scenarios/seed_push_lateral.yaml";
// 1 s with a diagonal push on the physical plant: IS-MPC solves a QP per
// tick, so its runs are kept short.
const std::string kShort = STEPLAB_SOURCE_DIR "/tests/robustness/scenarios/short_push.yaml";

// A measured time, not a result: solve_time_us, wall_time_s, any *_time_us /
// *_time_s (max_timing_change_s is a result and is compared).
bool IsTimingName(const std::string& name) {
  static const std::regex timing("(^|_)time_(us|s|ms)$|^wall_time|_time_us_");
  return std::regex_search(name, timing);
}

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

// log.csv with its timing columns blanked; the header says which they are.
std::string LogWithoutTiming(const std::string& csv, int* timing_columns) {
  const std::vector<std::string> lines = SplitLines(csv);
  if (lines.empty()) return "";
  const std::vector<std::string> header = SplitCsv(lines[0]);
  std::vector<bool> drop(header.size());
  *timing_columns = 0;
  for (size_t i = 0; i < header.size(); ++i) {
    drop[i] = IsTimingName(header[i]);
    *timing_columns += drop[i];
  }
  std::string out;
  for (const auto& line : lines) {
    std::vector<std::string> cells = SplitCsv(line);
    for (size_t i = 0; i < cells.size() && i < drop.size(); ++i)
      if (drop[i]) cells[i] = "-";
    for (size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + cells[i];
    out += "\n";
  }
  return out;
}

void DropTiming(nlohmann::json* j) {
  if (!j->is_object()) return;
  for (auto it = j->begin(); it != j->end();) {
    if (IsTimingName(it.key())) {
      it = j->erase(it);
    } else {
      DropTiming(&it.value());
      ++it;
    }
  }
}

nlohmann::json SummaryWithoutTiming(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text);
  DropTiming(&j);
  return j;
}

struct RunOutputs {
  std::string log, footsteps, summary;
};

RunOutputs ReadOutputs(const std::string& out) {
  return {Slurp(out + "/log.csv"), Slurp(out + "/footsteps.csv"), Slurp(out + "/summary.json")};
}

void ExpectSameApartFromTiming(const RunOutputs& a, const RunOutputs& b) {
  ASSERT_FALSE(a.log.empty());
  ASSERT_FALSE(a.footsteps.empty());
  ASSERT_FALSE(a.summary.empty());
  int timing_a = 0, timing_b = 0;
  const std::string log_a = LogWithoutTiming(a.log, &timing_a);
  const std::string log_b = LogWithoutTiming(b.log, &timing_b);
  EXPECT_GE(timing_a, 1) << "log.csv has no solve_time_us column";
  EXPECT_EQ(timing_a, timing_b);
  EXPECT_EQ(SplitLines(a.log).size(), SplitLines(b.log).size());
  if (log_a != log_b) {  // the first differing row, for the report
    const auto la = SplitLines(log_a), lb = SplitLines(log_b);
    for (size_t i = 0; i < std::min(la.size(), lb.size()); ++i)
      if (la[i] != lb[i]) {
        ADD_FAILURE() << "log.csv differs first at line " << i + 1 << ":\n" << la[i] << "\n" << lb[i];
        break;
      }
    if (la.size() != lb.size()) ADD_FAILURE() << "log.csv lengths differ";
  }
  EXPECT_EQ(a.footsteps, b.footsteps);
  const nlohmann::json sa = SummaryWithoutTiming(a.summary);
  const nlohmann::json sb = SummaryWithoutTiming(b.summary);
  EXPECT_EQ(sa, sb) << sa.dump(1) << "\nvs\n" << sb.dump(1);
  EXPECT_FALSE(sa.contains("wall_time_s"));
  EXPECT_TRUE(sa.contains("recovered"));
}

// Runs each argument list at the same time (one shell, all in background).
std::vector<int> RunAtOnce(const std::vector<std::vector<std::string>>& runs,
                           const std::vector<std::string>& dirs) {
  std::string script;
  for (size_t i = 0; i < runs.size(); ++i)
    script += "( " + SteplabCommand(runs[i], dirs[i]) + "; echo $? >" +
              ShellQuote(dirs[i] + "/status") + " ) & ";
  script += "wait";
  const int raw = std::system(("sh -c " + ShellQuote(script)).c_str());
  EXPECT_EQ(DecodeStatus(raw), 0);
  std::vector<int> status;
  for (const auto& d : dirs) {
    const std::string s = Slurp(d + "/status");
    status.push_back(s.empty() ? -1 : std::stoi(s));
  }
  return status;
}

std::vector<std::string> SimulateArgs(const std::string& scenario, const std::string& out,
                                      std::vector<std::string> extra) {
  std::vector<std::string> a = {"simulate", scenario, "--out", out, "--quiet"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// Sequential twice, then twice in parallel; all four must agree.
void CheckDeterministic(const std::string& name, const std::string& scenario,
                        const std::vector<std::string>& extra) {
  std::vector<std::string> dirs, outs;
  for (int i = 0; i < 4; ++i) {
    dirs.push_back(FreshDir(name + "_" + std::to_string(i)));
    outs.push_back(dirs.back() + "/out");
  }
  for (int i = 0; i < 2; ++i) {
    const ProcessResult r = RunSteplab(SimulateArgs(scenario, outs[i], extra), dirs[i]);
    ASSERT_EQ(r.exit_status, 0) << r.err;
  }
  const std::vector<int> status =
      RunAtOnce({SimulateArgs(scenario, outs[2], extra), SimulateArgs(scenario, outs[3], extra)},
                {dirs[2], dirs[3]});
  ASSERT_EQ(status, (std::vector<int>{0, 0})) << Slurp(dirs[2] + "/stderr.txt")
                                              << Slurp(dirs[3] + "/stderr.txt");
  const RunOutputs first = ReadOutputs(outs[0]);
  for (int i = 1; i < 4; ++i) {
    SCOPED_TRACE("run " + std::to_string(i) + (i >= 2 ? " (parallel)" : " (sequential)"));
    ExpectSameApartFromTiming(first, ReadOutputs(outs[i]));
  }
}

bool HasController(const std::string& name) {
  const std::string dir = FreshDir("help");
  const ProcessResult r = RunSteplab({"simulate", "--help"}, dir);
  return r.out.find(name) != std::string::npos;
}

TEST(TimingNames, AreRecognised) {
  EXPECT_TRUE(IsTimingName("solve_time_us"));
  EXPECT_TRUE(IsTimingName("wall_time_s"));
  EXPECT_TRUE(IsTimingName("update_time_us"));
  EXPECT_FALSE(IsTimingName("max_timing_change_s"));
  EXPECT_FALSE(IsTimingName("t_impact"));
  EXPECT_FALSE(IsTimingName("t"));
  EXPECT_FALSE(IsTimingName("t_start_s"));
}

TEST(Determinism, DcmSagittalPush) { CheckDeterministic("dcm_sagittal", kSagittal, {"--controller", "dcm"}); }

TEST(Determinism, DcmLateralPushPhysicalPlant) {
  CheckDeterministic("dcm_lateral_physical", kLateral,
                     {"--controller", "dcm", "--plant", "physical"});
}

TEST(Determinism, IsmpcSparse) {
  if (!HasController("ismpc")) GTEST_SKIP() << "no ismpc controller in this steplab";
  CheckDeterministic("ismpc_sparse", kShort, {"--controller", "ismpc", "--solver", "sparse"});
}

TEST(Determinism, IsmpcDense) {
  if (!HasController("ismpc")) GTEST_SKIP() << "no ismpc controller in this steplab";
  CheckDeterministic("ismpc_dense", kShort,
                     {"--controller", "ismpc", "--solver", "dense", "--formulation", "condensed"});
}

}  // namespace
}  // namespace steplab::robustness
