// The round trip `steplab export-qp` → `steplab solve-qp` reproduces the
// controller's own solution: for every exported tick of an IS-MPC run
// (condensed and sparse QP) and of a DCM run (step adapter), solved with the
// sparse solver in the loop and again from the MAT file, the objective agrees
// within 1e-6 relative and x within 1e-6. The exported QP is also checked to
// be the problem the solution solves (its residuals are small).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/qp_data.h"
#include "qp/mat_io.h"
#include "qp/qp_result.h"
#include "qp/sparse_ipm_solver.h"
#include "run_steplab.h"

namespace {

namespace fs = std::filesystem;
using steplab::test::RunSteplab;
using steplab::test::Scenario;

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  nlohmann::json j;
  in >> j;
  return j;
}

class ExportRoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("steplab_export_roundtrip_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Exports, re-solves with solve-qp and with the library, compares.
  void RoundTrip(const std::string& export_args, int expected_files) {
    const std::string out = (dir_ / "qps").string();
    const auto e = RunSteplab("export-qp " + export_args + " --solver sparse --out " + out);
    ASSERT_EQ(e.status, 0) << e.output;
    const std::vector<std::string> files = steplab::qp::ListQpFiles(out);
    ASSERT_EQ(static_cast<int>(files.size()), expected_files) << e.output;
    const nlohmann::json manifest = ReadJson(fs::path(out) / "export.json");
    EXPECT_EQ(manifest["solver"], "sparse");
    EXPECT_EQ(static_cast<int>(manifest["files"].size()), expected_files);

    const std::string json = (dir_ / "solve.json").string();
    const auto s = RunSteplab("solve-qp " + out + " --solver sparse --json " + json);
    ASSERT_EQ(s.status, 0) << s.output;
    std::map<std::string, nlohmann::json> solved;
    const nlohmann::json results = ReadJson(json);
    for (const auto& p : results["problems"]) solved[p["name"].get<std::string>()] = p;

    for (const std::string& file : files) {
      const std::string name = steplab::qp::QpNameFromPath(file);
      SCOPED_TRACE(name);
      const nlohmann::json sol = ReadJson(fs::path(out) / (name + ".solution.json"));
      ASSERT_EQ(sol["status"], "solved");
      const std::vector<double> x_ref = sol["x"];
      const double f_ref = sol["objective"];
      const steplab::model::QpData qp = steplab::qp::ReadQpMat(file);
      ASSERT_EQ(static_cast<int>(x_ref.size()), qp.n());
      ASSERT_EQ(static_cast<int>(sol["y"].size()), qp.m());
      // The exported QP is the one the solution solves.
      const Eigen::Map<const Eigen::VectorXd> xr(x_ref.data(), qp.n());
      const std::vector<double> y_ref = sol["y"];
      const auto res = steplab::model::ComputeQpResiduals(
          qp, xr, Eigen::Map<const Eigen::VectorXd>(y_ref.data(), qp.m()));
      EXPECT_LT(res.primal, 1e-5);
      EXPECT_LT(res.dual, 1e-5);

      // solve-qp reproduces the objective.
      ASSERT_TRUE(solved.count(name)) << s.output;
      EXPECT_EQ(solved[name]["status"], "solved");
      const double f = solved[name]["objective"];
      EXPECT_LE(std::abs(f - f_ref), 1e-6 * std::max(1.0, std::abs(f_ref)));

      // The same solver on the file reproduces x.
      steplab::qp::SparseIpmSolver ipm;
      ipm.Setup(qp);
      steplab::qp::QpResult r;
      ASSERT_EQ(ipm.Solve(qp, &r), steplab::model::SolveStatus::kSolved);
      EXPECT_LE((r.x - xr).lpNorm<Eigen::Infinity>(), 1e-6);
      EXPECT_LE(std::abs(steplab::model::QpObjective(qp, r.x) - f_ref),
                1e-6 * std::max(1.0, std::abs(f_ref)));
    }
  }

  fs::path dir_;
};

TEST_F(ExportRoundTrip, IsmpcCondensed) {
  RoundTrip(Scenario("seed_push_sagittal.yaml") + " --controller ismpc --ticks 120:122", 3);
}

TEST_F(ExportRoundTrip, IsmpcSparseFormulationPeriodicTail) {
  RoundTrip(Scenario("seed_push_sagittal.yaml") +
                " --controller ismpc --formulation sparse --tail periodic --ticks 60:61",
            2);
}

TEST_F(ExportRoundTrip, DcmStepAdapter) {
  // The first single support starts after the initial double support; 40
  // ticks from t = 0.3 s hold some single-support ticks (the count is checked
  // against the manifest, not fixed here).
  const std::string out = (dir_ / "count").string();
  const auto e = RunSteplab("export-qp " + Scenario("seed_nominal.yaml") +
                            " --controller dcm --solver sparse --ticks 30:70 --out " + out);
  ASSERT_EQ(e.status, 0) << e.output;
  const int n = static_cast<int>(steplab::qp::ListQpFiles(out).size());
  ASSERT_GT(n, 0);
  ASSERT_LE(n, 41);
  fs::remove_all(out);
  RoundTrip(Scenario("seed_nominal.yaml") + " --controller dcm --ticks 30:70", n);
}

// The exported point is a native solver's: with Ipopt in the loop the
// exported QP is solved again (auto, native for a QP) and its residuals on
// the exported QP are those of an active-set solution, far below Ipopt's
// tolerance; the run's own answer is kept beside it.
TEST_F(ExportRoundTrip, ReferenceIsSolvedAgainNativelyWhenIpoptRan) {
  const std::string out = (dir_ / "ipopt").string();
  const auto e = RunSteplab("export-qp " + Scenario("seed_nominal.yaml") +
                            " --controller dcm --solver ipopt --ticks 30:70 --out " + out);
  ASSERT_EQ(e.status, 0) << e.output;
  const nlohmann::json manifest = ReadJson(fs::path(out) / "export.json");
  EXPECT_EQ(manifest["solver"], "ipopt");
  EXPECT_EQ(manifest["solver_backends"], nlohmann::json::array({"ipopt"}));
  EXPECT_EQ(manifest["formulation"], "step_adapter");
  EXPECT_EQ(manifest["scenario_name"], "seed_nominal");
  EXPECT_TRUE(manifest["steplab"]["version"].is_string());
  ASSERT_GT(manifest["files"].size(), 0u);
  for (const auto& f : manifest["files"]) {
    EXPECT_EQ(f["reference"], "resolved");
    const nlohmann::json sol = ReadJson(fs::path(out) / f["solution"].get<std::string>());
    EXPECT_EQ(sol["reference"]["source"], "resolved");
    EXPECT_EQ(sol["reference"]["backend"], "dense");  // 5 variables: auto's choice
    EXPECT_EQ(sol["status"], "solved");
    EXPECT_LT(sol["reference"]["primal_residual"].get<double>(), 1e-9);
    EXPECT_LT(sol["reference"]["dual_residual"].get<double>(), 1e-9);
    EXPECT_EQ(sol["run"]["backend"], "ipopt");
    EXPECT_TRUE(sol["run"].contains("dual_residual"));
    // The two points are the same minimiser to Ipopt's accuracy.
    const std::vector<double> x = sol["x"];
    ASSERT_EQ(x.size(), static_cast<size_t>(sol["n"].get<int>()));
    EXPECT_NEAR(sol["objective"].get<double>(), sol["run"]["objective"].get<double>(),
                1e-5 * std::max(1.0, std::abs(sol["objective"].get<double>())));
  }
}

// Without --solver the run uses the default, auto, and its (native) point
// is exported as it is.
TEST_F(ExportRoundTrip, DefaultSolverIsAutoAndItsPointIsExported) {
  const std::string out = (dir_ / "auto").string();
  const auto e = RunSteplab("export-qp " + Scenario("seed_push_sagittal.yaml") +
                            " --controller ismpc --ticks 10:11 --out " + out);
  ASSERT_EQ(e.status, 0) << e.output;
  const nlohmann::json manifest = ReadJson(fs::path(out) / "export.json");
  EXPECT_EQ(manifest["solver"], "auto");
  EXPECT_EQ(manifest["formulation"], "offset");
  EXPECT_EQ(manifest["solver_backends"], nlohmann::json::array({"pdas"}));
  for (const auto& f : manifest["files"]) {
    EXPECT_EQ(f["reference"], "run");
    const nlohmann::json sol = ReadJson(fs::path(out) / f["solution"].get<std::string>());
    EXPECT_EQ(sol["reference"]["backend"], "pdas");
    EXPECT_EQ(sol["run"]["backend"], "pdas");
        EXPECT_LT(sol["reference"]["primal_residual"].get<double>(), 1e-9);
  }
}

// The whole-body QPs of the humanoid (docs/humanoid.md): one file per physics
// step of the exported ticks, each with its contact set, and solve-qp
// reproducing the reference objective.
TEST_F(ExportRoundTrip, WholeBodyQpsOfTheRobot) {
  const std::string out = (dir_ / "wbc").string();
  const auto e = RunSteplab("export-qp " + Scenario("seed_nominal.yaml") +
                            " --controller ismpc --plant mujoco --qp wholebody --ticks 60:60 "
                            "--out " + out);
  ASSERT_EQ(e.status, 0) << e.output;
  const std::vector<std::string> files = steplab::qp::ListQpFiles(out);
  ASSERT_EQ(files.size(), 10u) << e.output;  // ten 1 ms physics steps per 10 ms tick
  const nlohmann::json manifest = ReadJson(fs::path(out) / "export.json");
  EXPECT_EQ(manifest["qp"], "wholebody");
  EXPECT_EQ(manifest["plant"], "mujoco");
  ASSERT_EQ(manifest["files"].size(), 10u);
  for (int s = 0; s < 10; ++s) {
    const nlohmann::json& f = manifest["files"][s];
    EXPECT_EQ(f["tick"], 60);
    EXPECT_EQ(f["substep"], s);
    EXPECT_EQ(f["contacts"], "left");  // t = 0.60 s: single support on the left foot
    EXPECT_EQ(f["status"], "solved");
  }
  const std::string json = (dir_ / "solve.json").string();
  const auto s = RunSteplab("solve-qp " + out + " --solver dense --json " + json);
  ASSERT_EQ(s.status, 0) << s.output;
  const nlohmann::json results = ReadJson(json);
  ASSERT_EQ(results["problems"].size(), 10u);
  for (const auto& p : results["problems"]) {
    const std::string name = p["name"];
    SCOPED_TRACE(name);
    EXPECT_EQ(name.size(), std::string("tick_000060_00").size());
    const nlohmann::json sol = ReadJson(fs::path(out) / (name + ".solution.json"));
    const double f_ref = sol["objective"];
    EXPECT_EQ(p["status"], "solved");
    EXPECT_LE(std::abs(p["objective"].get<double>() - f_ref), 1e-6 * std::max(1.0, std::abs(f_ref)));
  }
}

}  // namespace
