#include "sim/output_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "capture_point_controller.h"
#include "sim/run.h"
#include "walk/robot.h"

namespace steplab::sim {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(WriteLogCsv, HeaderAndRows) {
  SimulationLog log(2, {"extra_a"});
  for (int k = 0; k < 2; ++k) {
    double* r = log.AppendRow(k == 0 ? 'D' : 'L', "solved", "Solve_Succeeded", k == 1);
    for (int c = 0; c < log.width(); ++c) r[c] = k * 100 + c + 0.5;
  }
  std::ostringstream out;
  WriteLogCsv(out, log);
  const auto lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "t,com_x,com_y,comdot_x,comdot_y,dcm_x,dcm_y,zmp_cmd_x,zmp_cmd_y,zmp_x,zmp_y,"
            "support,zmp_violation_m,push_x,push_y,solve_time_us,solver_status,solver_detail,"
            "fallback,extra_a");
  EXPECT_EQ(lines[1],
            "0.5,1.5,2.5,3.5,4.5,5.5,6.5,7.5,8.5,9.5,10.5,D,11.5,12.5,13.5,14.5,solved,"
            "Solve_Succeeded,0,15.5");
  EXPECT_EQ(lines[2].substr(0, 6), "100.5,");
  EXPECT_NE(lines[2].find(",L,111.5,"), std::string::npos);
  EXPECT_EQ(lines[2].substr(lines[2].size() - 8), ",1,115.5");
  EXPECT_THROW(log.AppendRow('D', "", "", false), std::length_error);
}

TEST(WriteFootstepsCsv, NominalThenExecuted) {
  walk::FootstepPlan nominal = testing::StandingPlan(), executed = nominal;
  executed.steps[1].position.x() = 0.25;
  std::ostringstream out;
  WriteFootstepsCsv(out, nominal, executed);
  const auto lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "index,foot,x,y,theta,t_impact,plan");
  EXPECT_EQ(lines[1], "0,R,0,-0.1,0,0,nominal");
  EXPECT_EQ(lines[2], "1,L,0,0.1,0,0,nominal");
  EXPECT_EQ(lines[4], "1,L,0.25,0.1,0,0,executed");
}

RunReport Report() {
  RunReport report;
  report.controller = "capture_point";
  report.solver = "closed_form";
  report.plant = scenario::PlantMode::kPhysical;
  report.push.force_n = 94;
  report.push.direction = "x";
  report.push.step = 6;
  report.push.offset_s = 0.15;
  report.push.duration_s = 0.1;
  report.push.t_start_s = 2.45;
  report.result.verdict.recovered = true;
  report.result.ticks = 800;
  report.result.qp_failures = 2;
  report.result.solve_time = ComputeSolveTimeStats({1, 2, 3, 4});
  report.result.plan_change.steps_adapted = 3;
  report.solver_backends = {"dense", "sparse"};
  return report;
}

TEST(SummaryJson, HasExactlyTheDocumentedFields) {
  const nlohmann::ordered_json j = SummaryJson(Report());
  std::vector<std::string> keys;
  for (const auto& kv : j.items()) keys.push_back(kv.key());
  const std::vector<std::string> expected = {
      "controller",    "tail",          "solver",          "solver_backends", "plant",
      "push",          "recovered",     "fell",            "max_zmp_violation_m",
      "steps_adapted", "max_step_change_m", "max_timing_change_s", "solve_time_us",
      "ticks",         "wall_time_s",   "qp_failures",     "fallback_ticks"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(j["controller"], "capture_point");
  EXPECT_TRUE(j["tail"].is_null());
  EXPECT_EQ(j["plant"], "physical");
  EXPECT_EQ(j["push"]["force_n"], 94.0);
  EXPECT_EQ(j["push"]["direction"], "x");
  EXPECT_EQ(j["push"]["step"], 6);
  EXPECT_EQ(j["push"]["offset_s"], 0.15);
  EXPECT_EQ(j["push"]["duration_s"], 0.1);
  EXPECT_EQ(j["recovered"], true);
  EXPECT_EQ(j["steps_adapted"], 3);
  EXPECT_EQ(j["solve_time_us"]["median"], 2.0);
  EXPECT_EQ(j["solve_time_us"]["max"], 4.0);
  EXPECT_EQ(j["qp_failures"], 2);
  EXPECT_EQ(j["solver_backends"], (std::vector<std::string>{"dense", "sparse"}));
  // No solves: null statistics, not zeros.
  RunReport none = Report();
  none.result.solve_time = ComputeSolveTimeStats({});
  EXPECT_TRUE(SummaryJson(none)["solve_time_us"]["p99"].is_null());
}

TEST(WriteRunOutputs, WritesThreeFilesAndNoTemporaries) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / "steplab_output_files_test").string();
  std::filesystem::remove_all(dir);
  RunReport report = Report();
  report.result.log = SimulationLog(0, {});
  report.result.nominal = report.result.executed = testing::StandingPlan();
  WriteRunOutputs(dir + "/nested", report);
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/nested")) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"footsteps.csv", "log.csv", "summary.json"}));
  std::ifstream in(dir + "/nested/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["ticks"], 800);
  std::filesystem::remove_all(dir);
  EXPECT_THROW(WriteFileAtomically("/nonexistent_dir/x.csv", "x"), std::runtime_error);
}

}  // namespace
}  // namespace steplab::sim
