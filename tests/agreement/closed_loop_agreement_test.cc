// Issue 7's "Done when": both controllers run every seed scenario with
// `--solver auto` choosing a native solver for every QP, and the results
// match their Ipopt runs: the same verdict (sim/verdict.h) and the executed
// footsteps within 1 mm and 1 ms (sim::ComparePlans, the tolerances
// summary.json's steps_adapted uses). IS-MPC runs with its default tail and
// the formulation `steplab compare` uses (sparse); the plant is the
// scenario's (ideal). Each case prints one line of the comparison table.
#include <gtest/gtest.h>

#include <cstdio>
#include <ostream>
#include <string>
#include <tuple>

#include "agreement_common.h"
#include "sim/plan_comparison.h"

namespace steplab::agreement {
namespace {

struct Case {
  const char* scenario;
  const char* controller;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.scenario << " / " << c.controller; }

class ClosedLoopAgreement : public ::testing::TestWithParam<Case> {};

sim::SimulateOverrides Flags(const Case& c, const char* solver) {
  sim::SimulateOverrides f;
  f.controller = c.controller;
  f.solver = solver;
  // `steplab compare`'s IS-MPC formulation (formulations/cli/compare_command.cc).
  if (f.controller == "ismpc") f.formulation = "sparse";
  return f;
}

std::string Verdict(const sim::Verdict& v) {
  return v.recovered ? "recovered" : (v.fell ? "fell" : "not settled");
}

TEST_P(ClosedLoopAgreement, AutoIsNativeAndMatchesIpopt) {
  const Case c = GetParam();
  const scenario::Scenario s = SeedScenario(c.scenario);
  const ObservedRun native = RunObserved(s, Flags(c, "auto"));
  const ObservedRun ipopt = RunObserved(s, Flags(c, "ipopt"));

  // auto picked a native back-end for every QP; the status names say so too
  // (none of Ipopt's appears in the auto run).
  ASSERT_GT(native.qps, 0);
  EXPECT_EQ(native.solver_name, "auto");
  EXPECT_EQ(native.auto_backends.count("ipopt"), 0u);
  for (const std::string& status : ipopt.solver_statuses) {
    EXPECT_EQ(native.solver_statuses.count(status), 0u)
        << "the auto run reports Ipopt's status '" << status << "'";
  }
  EXPECT_EQ(ipopt.solver_name, "ipopt");
  EXPECT_EQ(native.qps, ipopt.qps);  // same ticks with a QP
  EXPECT_EQ(native.report.result.qp_failures, 0);
  EXPECT_EQ(ipopt.report.result.qp_failures, 0);
  EXPECT_EQ(native.report.result.fallback_ticks, ipopt.report.result.fallback_ticks);

  // Same verdict, same footsteps.
  const sim::Verdict& vn = native.report.result.verdict;
  const sim::Verdict& vi = ipopt.report.result.verdict;
  EXPECT_EQ(vn.recovered, vi.recovered) << vn.detail << " / " << vi.detail;
  EXPECT_EQ(vn.fell, vi.fell) << vn.detail << " / " << vi.detail;
  EXPECT_EQ(native.report.result.ticks, ipopt.report.result.ticks);
  const sim::PlanChange d =
      sim::ComparePlans(ipopt.report.result.executed, native.report.result.executed, 1e-3, 1e-3);
  EXPECT_EQ(native.report.result.executed.size(), ipopt.report.result.executed.size());
  EXPECT_EQ(d.steps_adapted, 0) << "footsteps farther apart than 1 mm / 1 ms: max "
                                << d.max_step_change_m << " m, " << d.max_timing_change_s << " s";
  // The seed scenarios are all recoverable (docs/results.md).
  EXPECT_TRUE(vi.recovered) << vi.detail;

  std::string backends;
  for (const std::string& b : native.auto_backends) backends += (backends.empty() ? "" : "+") + b;
  std::printf(
      "| %s | %s%s | %s | %s | %d | %s | %.3g | %.3g | %.2f | %.2f |\n", c.scenario, c.controller,
      native.tail ? (" (" + *native.tail + ", sparse)").c_str() : "", Verdict(vn).c_str(),
      Verdict(vi).c_str(), native.qps, backends.c_str(), d.max_step_change_m,
      d.max_timing_change_s, native.wall_time_s, ipopt.wall_time_s);
}

INSTANTIATE_TEST_SUITE_P(
    Seed, ClosedLoopAgreement,
    ::testing::Values(Case{"seed_nominal", "dcm"}, Case{"seed_nominal", "ismpc"},
                      Case{"seed_push_sagittal", "dcm"}, Case{"seed_push_sagittal", "ismpc"},
                      Case{"seed_push_lateral", "dcm"}, Case{"seed_push_lateral", "ismpc"}),
    [](const ::testing::TestParamInfo<Case>& info) {
      return std::string(info.param.scenario) + "_" + info.param.controller;
    });

}  // namespace
}  // namespace steplab::agreement
