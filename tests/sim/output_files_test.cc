#include "sim/output_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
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
            "fallback,swing_x,swing_y,swing_vx,swing_vy,extra_a");
  EXPECT_EQ(lines[1],
            "0.5,1.5,2.5,3.5,4.5,5.5,6.5,7.5,8.5,9.5,10.5,D,11.5,12.5,13.5,14.5,solved,"
            "Solve_Succeeded,0,15.5,16.5,17.5,18.5,19.5");
  EXPECT_EQ(lines[2].substr(0, 6), "100.5,");
  EXPECT_NE(lines[2].find(",L,111.5,"), std::string::npos);
  EXPECT_EQ(lines[2].substr(lines[2].size() - 32), ",1,115.5,116.5,117.5,118.5,119.5");
  EXPECT_THROW(log.AppendRow('D', "", "", false), std::length_error);
}

TEST(WriteFootstepsCsv, NominalThenExecutedWithTheLandings) {
  walk::FootstepPlan nominal = testing::StandingPlan(), executed = nominal;
  executed.steps[1].position.x() = 0.25;
  LandedFootstep landed;
  landed.index = 1;
  landed.commanded = {0.5, 0.125};
  landed.reached = false;
  landed.swing_duration_s = 0.36;
  landed.needed_speed_mps = std::numeric_limits<double>::infinity();
  std::ostringstream out;
  WriteFootstepsCsv(out, nominal, executed, {landed});
  const auto lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0],
            "index,foot,x,y,theta,t_impact,plan,commanded_x,commanded_y,reached,"
            "swing_duration_s,needed_swing_speed_mps");
  EXPECT_EQ(lines[1], "0,R,0,-0.1,0,0,nominal,,,,,");
  EXPECT_EQ(lines[2], "1,L,0,0.1,0,0,nominal,,,,,");  // nominal rows: never
  EXPECT_EQ(lines[3], "0,R,0,-0.1,0,0,executed,,,,,");  // did not land in the run
  EXPECT_EQ(lines[4], "1,L,0.25,0.1,0,0,executed,0.5,0.125,0,0.36,inf");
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
  report.result.verdict.capture = true;
  report.result.verdict.reachable = true;  // as a verdict never has it: only read back
  report.result.vrp_tolerance_m = 0.002;
  // Three landings: reached (1 m/s), short by 5 cm (3.5 m/s), reached (2 m/s).
  for (double needed : {1.0, 3.5, 2.0}) {
    LandedFootstep l;
    l.index = 2 + static_cast<int>(report.result.landings.size());
    l.commanded = {0.3, 0.1};
    l.foot = l.commanded;
    l.reached = needed < 3.0;
    if (!l.reached) l.foot.x() -= 0.05;
    l.needed_speed_mps = needed;
    report.result.landings.push_back(l);
  }
  report.result.ticks = 800;
  report.result.qp_failures = 2;
  report.result.solve_time = ComputeSolveTimeStats({1, 2, 3, 4});
  report.result.plan_change.steps_adapted = 3;
  report.solver_backends = {"dense", "sparse"};
  return report;
}

TEST(SummaryJson, NamesTheScenarioFormulationAndSteplab) {
  RunReport report = Report();
  report.scenario_file = "examples/scenarios/seed_push_sagittal.yaml";
  report.scenario_name = "seed_push_sagittal";
  report.formulation = "offset";
  report.steplab_version = "0.1.0";
  report.steplab_commit = "0123456789ab";
  const nlohmann::ordered_json j = SummaryJson(report);
  EXPECT_EQ(j["scenario"]["file"], "examples/scenarios/seed_push_sagittal.yaml");
  EXPECT_EQ(j["scenario"]["name"], "seed_push_sagittal");
  EXPECT_EQ(j["formulation"], "offset");
  EXPECT_EQ(j["steplab"]["version"], "0.1.0");
  EXPECT_EQ(j["steplab"]["git_commit"], "0123456789ab");
}

TEST(SummaryJson, HasExactlyTheDocumentedFields) {
  const nlohmann::ordered_json j = SummaryJson(Report());
  std::vector<std::string> keys;
  for (const auto& kv : j.items()) keys.push_back(kv.key());
  const std::vector<std::string> expected = {
      "scenario",      "controller",    "tail",            "formulation",     "solver",
      "solver_backends", "plant",       "push",            "recovered",       "fell",
      "criteria",      "vrp_tolerance_m", "max_zmp_violation_m", "swing",     "steps_adapted",
      "max_step_change_m", "max_timing_change_s", "solve_time_us", "ticks",   "wall_time_s",
      "qp_failures",   "fallback_ticks", "steplab"};
  EXPECT_EQ(keys, expected);
  // Who made the run: unknown (empty) version and commit are null.
  EXPECT_TRUE(j["steplab"]["version"].is_null());
  EXPECT_TRUE(j["steplab"]["git_commit"].is_null());
  EXPECT_TRUE(j["formulation"].is_null());
  std::vector<std::string> criteria, swing;
  for (const auto& kv : j["criteria"].items()) criteria.push_back(kv.key());
  for (const auto& kv : j["swing"].items()) swing.push_back(kv.key());
  EXPECT_EQ(criteria, (std::vector<std::string>{"capture", "vrp_feasible", "reachable",
                                                "recovered_strict"}));
  EXPECT_EQ(swing, (std::vector<std::string>{"max_speed_mps", "max_acceleration_mps2",
                                             "steps_landed", "unreached_steps",
                                             "max_landing_error_m", "max_needed_speed_mps",
                                             "steps_over_speed_limit"}));
  EXPECT_EQ(j["criteria"]["capture"], true);
  EXPECT_EQ(j["criteria"]["vrp_feasible"], false);
  EXPECT_EQ(j["criteria"]["reachable"], true);
  EXPECT_EQ(j["criteria"]["recovered_strict"], false);
  EXPECT_EQ(j["vrp_tolerance_m"], 0.002);
  EXPECT_EQ(j["swing"]["max_speed_mps"], 3.0);
  EXPECT_EQ(j["swing"]["max_acceleration_mps2"], 20.0);
  EXPECT_EQ(j["swing"]["steps_landed"], 3);
  EXPECT_EQ(j["swing"]["unreached_steps"], 1);
  EXPECT_NEAR(j["swing"]["max_landing_error_m"].get<double>(), 0.05, 1e-15);
  EXPECT_EQ(j["swing"]["max_needed_speed_mps"], 3.5);
  EXPECT_EQ(j["swing"]["steps_over_speed_limit"], 1);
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
  // A step even bang-bang could not make: null, and over the limit.
  none.result.landings[0].needed_speed_mps = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(SummaryJson(none)["swing"]["max_needed_speed_mps"].is_null());
  EXPECT_EQ(SummaryJson(none)["swing"]["steps_over_speed_limit"], 2);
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
