// `steplab capability`: the search (coarse sweep, then bisection per
// criterion inside its bracket) on synthetic probes with exact answers, and
// the command as a user runs it: bad flags exit 2 and write nothing; a small
// real search is self-consistent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../../formulations/cli/capability_search.h"
#include "../export/run_steplab.h"

namespace steplab::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A pass/fail rule per criterion; the probe records every batch it gets.
struct SyntheticPlant {
  std::map<std::string, std::function<bool(double)>> passes;
  std::vector<std::vector<double>> batches;

  CapabilityProbe Probe() {
    return [this](const std::vector<double>& forces) {
      batches.push_back(forces);
      std::vector<CriterionVerdicts> out;
      for (double f : forces) {
        CriterionVerdicts v;
        for (const auto& [name, rule] : passes) v[name] = rule(f);
        out.push_back(v);
      }
      return out;
    };
  }
};

// The search over 0..400 N, coarse step 10 N, resolution 1 N.
CapabilitySearchResult Search(SyntheticPlant* plant, std::vector<std::string> criteria) {
  CapabilitySearchParams p;
  p.max_force_n = 400;
  p.coarse_step_n = 10;
  p.resolution_n = 1;
  p.criteria = std::move(criteria);
  return SearchCapability(p, plant->Probe());
}

std::vector<double> Range(double from, double to, double step) {
  std::vector<double> v;
  for (double f = from; f <= to + 1e-9; f += step) v.push_back(f);
  return v;
}

TEST(CoarseForces, EveryStepAndTheMaximumOnce) {
  EXPECT_EQ(CoarseForces(60, 30), (std::vector<double>{0, 30, 60}));
  EXPECT_EQ(CoarseForces(95, 10), (std::vector<double>{0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 95}));
  EXPECT_EQ(CoarseForces(400, 10).size(), 41u);
}

TEST(CapabilitySearch, MonotoneBisectsEachCriterionInsideItsCoarseBracket) {
  SyntheticPlant plant;
  plant.passes["capture"] = [](double f) { return f <= 157; };
  plant.passes["vrp_feasible"] = [](double f) { return f <= 96; };
  const CapabilitySearchResult r = Search(&plant, {"capture", "vrp_feasible"});
  const CriterionCapability& capture = r.criteria.at("capture");
  EXPECT_EQ(capture.max_recoverable_force_n, 157.0);
  EXPECT_EQ(capture.first_failure_n, 158.0);
  EXPECT_TRUE(capture.bracketed);
  EXPECT_TRUE(capture.monotone);
  EXPECT_TRUE(capture.recovered_above_failure_n.empty());
  const CriterionCapability& vrp = r.criteria.at("vrp_feasible");
  EXPECT_EQ(vrp.max_recoverable_force_n, 96.0);
  EXPECT_EQ(vrp.first_failure_n, 97.0);
  EXPECT_TRUE(vrp.monotone);
  // One coarse batch of all 41 forces, then refinement strictly inside the
  // brackets (150, 160) and (90, 100).
  ASSERT_GE(plant.batches.size(), 2u);
  EXPECT_EQ(plant.batches[0], CoarseForces(400, 10));
  std::set<double> refined;
  for (size_t b = 1; b < plant.batches.size(); ++b)
    for (double f : plant.batches[b]) {
      EXPECT_TRUE((f > 150 && f < 160) || (f > 90 && f < 100)) << f;
      refined.insert(f);
    }
  EXPECT_EQ(refined, (std::set<double>{155, 158, 157, 95, 98, 97, 96}));
  EXPECT_EQ(r.trials.size(), 41u + refined.size());
}

TEST(CapabilitySearch, WindowOfRecoveryAboveTheFirstFailureIsReportedNotBelieved) {
  // IS-MPC along −x, as measured: falls at 304–339 N, recovers at 340–395 N.
  // Bisection over [0, 400] would have reported 395 N.
  SyntheticPlant plant;
  plant.passes["capture"] = [](double f) { return f <= 303 || (f >= 340 && f <= 395); };
  const CapabilitySearchResult r = Search(&plant, {"capture"});
  const CriterionCapability& c = r.criteria.at("capture");
  EXPECT_EQ(c.max_recoverable_force_n, 303.0);
  EXPECT_EQ(c.first_failure_n, 304.0);
  EXPECT_TRUE(c.bracketed);
  EXPECT_FALSE(c.monotone);
  EXPECT_EQ(c.recovered_above_failure_n, Range(340, 390, 10));
}

TEST(CapabilitySearch, AllPassIsUnbracketedAtTheMaximum) {
  SyntheticPlant plant;
  for (const auto& name : CapabilityCriteria()) plant.passes[name] = [](double) { return true; };
  const CapabilitySearchResult r = Search(&plant, CapabilityCriteria());
  ASSERT_EQ(r.criteria.size(), 4u);
  for (const auto& [name, c] : r.criteria) {
    EXPECT_EQ(c.max_recoverable_force_n, 400.0) << name;
    EXPECT_FALSE(c.first_failure_n) << name;
    EXPECT_FALSE(c.bracketed) << name;
    EXPECT_TRUE(c.monotone) << name;
  }
  EXPECT_EQ(plant.batches.size(), 1u);  // no refinement
  EXPECT_EQ(r.trials.size(), 41u);
}

TEST(CapabilitySearch, NominalFailureHasNoRecoverableForce) {
  SyntheticPlant plant;
  plant.passes["capture"] = [](double) { return false; };
  plant.passes["reachable"] = [](double f) { return f > 0; };  // fails only unpushed
  const CapabilitySearchResult r = Search(&plant, {"capture", "reachable"});
  const CriterionCapability& never = r.criteria.at("capture");
  EXPECT_FALSE(never.max_recoverable_force_n);
  EXPECT_EQ(never.first_failure_n, 0.0);
  EXPECT_TRUE(never.bracketed);
  EXPECT_TRUE(never.monotone);
  const CriterionCapability& only0 = r.criteria.at("reachable");
  EXPECT_FALSE(only0.max_recoverable_force_n);
  EXPECT_EQ(only0.first_failure_n, 0.0);
  EXPECT_FALSE(only0.monotone);
  EXPECT_EQ(only0.recovered_above_failure_n, Range(10, 400, 10));
  EXPECT_EQ(r.trials.size(), 41u);  // nothing to bisect below 0 N
}

TEST(CapabilitySearch, FailureNarrowerThanTheCoarseStepIsMissed) {
  // The documented limitation: a failure window between two passing coarse
  // forces is not seen.
  SyntheticPlant plant;
  plant.passes["capture"] = [](double f) { return !(f >= 42 && f <= 48); };
  const CapabilitySearchResult r = Search(&plant, {"capture"});
  const CriterionCapability& c = r.criteria.at("capture");
  EXPECT_EQ(c.max_recoverable_force_n, 400.0);
  EXPECT_FALSE(c.bracketed);
  EXPECT_TRUE(c.monotone);
}

TEST(CapabilitySearch, EveryForceTriedCountsForEveryCriterion) {
  // vrp_feasible's bisection tries 95 N, where capture fails in a window the
  // coarse sweep missed: capture's answer is then bracketed below 95 N.
  SyntheticPlant plant;
  plant.passes["capture"] = [](double f) { return !(f > 94.5 && f < 95.5); };
  plant.passes["vrp_feasible"] = [](double f) { return f <= 96; };
  const CapabilitySearchResult r = Search(&plant, {"capture", "vrp_feasible"});
  const CriterionCapability& c = r.criteria.at("capture");
  EXPECT_EQ(c.max_recoverable_force_n, 94.0);
  EXPECT_EQ(c.first_failure_n, 95.0);
  EXPECT_FALSE(c.monotone);
  std::vector<double> above{96, 97, 98};
  for (double f : Range(100, 400, 10)) above.push_back(f);
  EXPECT_EQ(c.recovered_above_failure_n, above);
  EXPECT_EQ(r.criteria.at("vrp_feasible").max_recoverable_force_n, 96.0);
}

// ---- the command ----

using test::Result;
using test::RunSteplab;

class CapabilityCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("steplab_capability_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    out_ = (dir_ / "out").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `steplab capability` of the DCM controller on the sagittal seed push.
  Result Capability(const std::string& flags) {
    return RunSteplab("capability " + test::Scenario("seed_push_sagittal.yaml") +
                      " --controller dcm --jobs 1 --out " + out_ + " " + flags);
  }
  bool OutputWritten() const { return fs::exists(out_) && !fs::is_empty(out_); }

  fs::path dir_;
  std::string out_;
};

TEST_F(CapabilityCli, BadSearchFlagsExitTwoAndWriteNothing) {
  const std::string cases[][2] = {
      {"--criterion fell", "--criterion"},
      {"--criterion ''", "--criterion"},
      {"--coarse-step 0", "--coarse-step: expected a force in (0, --max-force = 400.0] N"},
      {"--coarse-step -10", "--coarse-step: expected"},
      {"--coarse-step nan", "--coarse-step: expected"},
      {"--coarse-step 500", "--coarse-step: expected a force in (0, --max-force = 400.0] N"},
      {"--coarse-step 0.1", "(at most 1000 coarse runs)"},
      {"--coarse-step abc", "--coarse-step"},
      {"--resolution 0", "--resolution: expected a force in (0, --coarse-step = 10.0] N"},
      {"--resolution 20", "--resolution: expected a force in (0, --coarse-step = 10.0] N"},
      {"--resolution inf", "--resolution: expected"},
      {"--max-force -1", "--max-force: expected"},
      {"--jobs 0", "--jobs"},
  };
  for (const auto& c : cases) {
    const Result r = Capability("--direction x " + c[0]);
    EXPECT_EQ(r.status, 2) << c[0] << "\n" << r.output;
    EXPECT_NE(r.output.find(c[1]), std::string::npos) << c[0] << "\n" << r.output;
    EXPECT_FALSE(OutputWritten()) << c[0];
  }
  const Result r = Capability("--direction up");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--direction: expected x, y or an angle"), std::string::npos);
  EXPECT_FALSE(OutputWritten());
}

TEST_F(CapabilityCli, HelpNamesTheSearchFlagsWithUnits) {
  const Result r = RunSteplab("capability --help");
  EXPECT_EQ(r.status, 0);
  for (const char* needle : {"--criterion", "--coarse-step", "Coarse sweep step [N]",
                             "Bisection resolution [N]", "monotone"})
    EXPECT_NE(r.output.find(needle), std::string::npos) << needle << "\n" << r.output;
}

// A small real search: every criterion present, and every run at or below a
// criterion's max_recoverable_force_n passed under it.
TEST_F(CapabilityCli, SmallDcmSearchIsSelfConsistent) {
  const Result r = Capability("--direction y --max-force 60 --coarse-step 30 --resolution 5");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream f(fs::path(out_) / "capability.json");
  const json j = json::parse(f);
  EXPECT_EQ(j["search"]["coarse_step_n"], 30.0);
  EXPECT_EQ(j["search"]["resolution_n"], 5.0);
  const json& runs = j["runs"];
  ASSERT_GE(runs.size(), 3u);
  std::set<double> coarse;
  for (const auto& run : runs)
    if (run["stage"] == "coarse") coarse.insert(run["force_n"].get<double>());
  EXPECT_EQ(coarse, (std::set<double>{0, 30, 60}));
  for (const auto& name : CapabilityCriteria()) {
    ASSERT_TRUE(j["criteria"].contains(name)) << name;
    const json& c = j["criteria"][name];
    const bool has_max = c["max_recoverable_force_n"].is_number();
    const double max_n = has_max ? c["max_recoverable_force_n"].get<double>() : -1;
    std::vector<double> above;
    for (const auto& run : runs) {
      ASSERT_TRUE(run["criteria"][name].is_boolean()) << name;
      const double force = run["force_n"].get<double>();
      const bool ok = run["criteria"][name].get<bool>();
      EXPECT_TRUE(force > max_n || ok) << name << " at " << force;
      const bool failed_somewhere = c["first_failure_n"].is_number();
      const double first = failed_somewhere ? c["first_failure_n"].get<double>() : HUGE_VAL;
      EXPECT_TRUE(force >= first || ok) << name << " at " << force;
      EXPECT_TRUE(force != first || !ok) << name << " at " << force;
      if (force > first && ok) above.push_back(force);
    }
    std::sort(above.begin(), above.end());
    EXPECT_EQ(c["recovered_above_failure_n"].get<std::vector<double>>(), above) << name;
    EXPECT_EQ(c["monotone"].get<bool>(), above.empty()) << name;
    EXPECT_EQ(c["bracketed"].get<bool>(), c["first_failure_n"].is_number()) << name;
    if (c["bracketed"].get<bool>() && has_max) {  // resolved to the resolution
      EXPECT_LE(c["first_failure_n"].get<double>() - max_n, 5.0 + 1e-9) << name;
    }
  }
}

}  // namespace
}  // namespace steplab::cli
