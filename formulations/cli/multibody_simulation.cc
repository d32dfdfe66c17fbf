#include "cli/multibody_simulation.h"

#include <chrono>
#include <filesystem>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "humanoid/humanoid_model.h"
#include "humanoid/mujoco_plant.h"
#include "lip/push.h"
#include "scenario/input_error.h"
#include "scenario/yaml_reader.h"
#include "sim/solve_stats.h"
#include "sim/verdict.h"
#include "walk/support_polygon.h"
#include "walk/swing_reach.h"

namespace steplab::cli {
namespace {

using humanoid::ContactReading;
using humanoid::MujocoPlant;

enum PlantColumn {
  kCopX,
  kCopY,
  kContactForceN,
  kTorsoTiltDeg,
  kTorqueRatioMax,
  kFootSlipM,
  kWbcTimeUs,
  kWbcFailures,
  kComAccelerationErrorMps2,
  kNumPlantColumns
};

char SupportLetter(const walk::FootstepPlan& plan, const walk::SupportPhase& phase) {
  if (phase.double_support) return 'D';
  return walk::FootLetter(plan.steps[phase.stance].foot);
}

// The skeleton's points (docs/visualization.md), in SkeletonPoints() order.
void RecordSkeleton(const MujocoPlant& plant, sim::BodyTrack* track) {
  const humanoid::HumanoidModel& m = plant.model();
  const auto put = [&](const Eigen::Vector3d& p) {
    track->xyz.push_back(p.x());
    track->xyz.push_back(p.y());
    track->xyz.push_back(p.z());
  };
  put(plant.com());
  put(plant.site_position(m.head_site()));
  put(Eigen::Map<const Eigen::Vector3d>(plant.data()->xpos + 3 * m.pelvis_body()));
  for (walk::Foot f : {walk::Foot::kLeft, walk::Foot::kRight}) {
    const humanoid::FootIndices& fi = m.foot(f);
    put(plant.site_position(fi.hip_site));
    put(plant.site_position(fi.knee_site));
    put(plant.site_position(fi.ankle_site));
    for (int k = 0; k < humanoid::kCornersPerFoot; ++k) put(plant.corner_position(f, k));
  }
  ++track->rows;
}

std::vector<std::string> SkeletonPoints() {
  std::vector<std::string> p = {"com", "head", "pelvis"};
  for (const char* side : {"l_", "r_"}) {
    for (const char* n : {"hip", "knee", "ankle", "sole_0", "sole_1", "sole_2", "sole_3"}) {
      p.push_back(std::string(side) + n);
    }
  }
  return p;
}

sim::SimulationResult Simulate(const sim::SimulationConfig& config,
                               const walk::FootstepPlan& nominal, control::Controller& controller) {
  return SimulateMultibody(config, nominal, controller,
                           ParseMultibodySettings(config.mujoco, config.scenario_file));
}

thread_local WholeBodyQpObserver wholebody_observer;

}  // namespace

ScopedWholeBodyQpObserver::ScopedWholeBodyQpObserver(WholeBodyQpObserver observer)
    : previous_(std::move(wholebody_observer)) {
  wholebody_observer = std::move(observer);
}

ScopedWholeBodyQpObserver::~ScopedWholeBodyQpObserver() {
  wholebody_observer = std::move(previous_);
}

const std::vector<std::string>& MultibodyLogColumns() {
  static const std::vector<std::string> names = {
      "cop_x", "cop_y", "contact_force_n", "torso_tilt_deg", "torque_ratio_max",
      "foot_slip_m", "wbc_time_us", "wbc_failures", "com_acc_error_mps2"};
  return names;
}

MultibodySettings ParseMultibodySettings(const YAML::Node& section, const std::string& file) {
  MultibodySettings m;
  scenario::YamlReader r(section, file, "mujoco");
  if (r.Has("model")) {
    const std::string model = r.String("model", "");
    const std::filesystem::path p(model);
    m.model_file = p.is_absolute() || file.empty()
                       ? model
                       : (std::filesystem::path(file).parent_path() / p).string();
    if (!std::filesystem::is_regular_file(m.model_file)) {
      r.Fail("model", "an MJCF file (absolute, or relative to the scenario file)",
             "'" + model + "' (no such file: " + m.model_file + ")");
    }
  }
  {
    scenario::YamlReader q = r.Child("wbc");
    wholebody::WholeBodyQpSettings& s = m.qp;
    m.wbc_solver = q.String("solver", m.wbc_solver);
    s.friction_coefficient = q.Double("friction", s.friction_coefficient, 0, 10, true);
    s.stance_damping_per_s = q.Double("stance_damping", s.stance_damping_per_s, 0, 1e4);
    s.com_weight = q.Double("com_weight", s.com_weight, 0, 1e8, true);
    s.swing_weight = q.Double("swing_weight", s.swing_weight, 0, 1e8, true);
    s.torso_weight = q.Double("torso_weight", s.torso_weight, 0, 1e8);
    s.posture_weight = q.Double("posture_weight", s.posture_weight, 0, 1e8, true);
    s.force_regularization = q.Double("force_regularization", s.force_regularization, 0, 1, true);
    s.torque_regularization =
        q.Double("torque_regularization", s.torque_regularization, 0, 1, true);
    if (m.wbc_solver.empty()) q.Fail("solver", "a solver name", "''");
    q.Finish();
  }
  {
    scenario::YamlReader w = r.Child("walker");
    wholebody::WalkerSettings& s = m.walker;
    s.com_kp_per_s2 = w.Double("com_kp", s.com_kp_per_s2, 0, 1e6);
    s.com_kd_per_s = w.Double("com_kd", s.com_kd_per_s, 0, 1e4);
    s.height_kp_per_s2 = w.Double("height_kp", s.height_kp_per_s2, 0, 1e6);
    s.height_kd_per_s = w.Double("height_kd", s.height_kd_per_s, 0, 1e4);
    s.swing_kp_per_s2 = w.Double("swing_kp", s.swing_kp_per_s2, 0, 1e6);
    s.swing_kd_per_s = w.Double("swing_kd", s.swing_kd_per_s, 0, 1e4);
    s.torso_kp_per_s2 = w.Double("torso_kp", s.torso_kp_per_s2, 0, 1e6);
    s.torso_kd_per_s = w.Double("torso_kd", s.torso_kd_per_s, 0, 1e4);
    s.posture_kp_per_s2 = w.Double("posture_kp", s.posture_kp_per_s2, 0, 1e6);
    s.posture_kd_per_s = w.Double("posture_kd", s.posture_kd_per_s, 0, 1e4);
    s.swing_apex_m = w.Double("swing_apex", s.swing_apex_m, 0, 0.5, true);
    s.late_descent_mps = w.Double("late_descent", s.late_descent_mps, 0, 5, true);
    w.Finish();
  }
  r.Finish();
  return m;
}

scenario::Scenario ScenarioForPlant(const scenario::Scenario& s,
                                    const sim::SimulateOverrides& flags) {
  const bool multibody =
      flags.plant ? *flags.plant == "mujoco" : s.plant == scenario::PlantMode::kMujoco;
  if (!multibody) return s;
  scenario::Scenario out = s;
  const MultibodySettings settings = ParseMultibodySettings(s.mujoco, s.file);  // input errors now
  const humanoid::HumanoidModel model(settings.model_file.empty() ? humanoid::DefaultModelPath()
                                                                  : settings.model_file);
  try {
    out.robot = model.LipParams(s.robot);
  } catch (const std::invalid_argument& e) {
    throw scenario::InputError(s.file + ": robot: " + e.what());
  }
  return out;
}

void EnableMultibodyPlant() { sim::RegisterMultibodySimulator(&Simulate); }

sim::SimulationResult SimulateMultibody(const sim::SimulationConfig& config,
                                        const walk::FootstepPlan& nominal,
                                        control::Controller& controller,
                                        const MultibodySettings& settings) {
  if (config.ticks < 0) throw std::invalid_argument("Simulate: negative number of ticks");
  if (nominal.size() < 2) throw std::invalid_argument("Simulate: the plan needs 2 footsteps");
  const humanoid::HumanoidModel model(settings.model_file.empty() ? humanoid::DefaultModelPath()
                                                                  : settings.model_file);
  const double h = model.timestep_s();
  const int substeps = static_cast<int>(std::llround(config.control_period_s / h));
  if (substeps < 1 || std::abs(substeps * h - config.control_period_s) > 1e-9) {
    throw std::invalid_argument("Simulate: the control period (" +
                                std::to_string(config.control_period_s) +
                                " s) must be a whole number of physics steps (" +
                                std::to_string(h) + " s)");
  }
  // The controllers were built with the scenario's robot; the LIP the
  // whole-body tasks use is the model's (mass, CoM height).
  const walk::RobotParams lip = model.LipParams(config.robot);

  sim::SimulationResult result;
  result.nominal = nominal;
  result.pushes = config.pushes;
  std::vector<std::string> columns = controller.LogColumns();
  const int n_controller = static_cast<int>(columns.size());
  for (const auto& c : MultibodyLogColumns()) columns.push_back(c);
  result.log = sim::SimulationLog(config.ticks, columns);
  std::vector<double> solve_times_us, wbc_times_us, com_acc_errors;
  solve_times_us.reserve(config.ticks);
  wbc_times_us.reserve(static_cast<size_t>(config.ticks) * substeps);
  com_acc_errors.reserve(static_cast<size_t>(config.ticks) * substeps);
  result.skeleton.points = SkeletonPoints();
  result.skeleton.xyz.reserve(static_cast<size_t>(config.ticks + 1) * 3 *
                              result.skeleton.points.size());
  sim::MultibodyStats& mb = result.multibody;
  mb.present = true;
  mb.model_file = model.path();
  mb.physics_timestep_s = h;

  const sim::RecoveryJudge judge(config.robot, config.verdict);
  result.capture_distance_m = judge.capture_distance_m();
  result.vrp_tolerance_m = config.verdict.vrp_tolerance_m;
  result.swing_limits = walk::SwingLimitsOf(config.robot);
  const lip::PushSchedule pushes(config.pushes);

  MujocoPlant plant(model);
  const walk::Footstep& a = nominal.steps[0];
  const walk::Footstep& b = nominal.steps[1];
  const double t0 = nominal.steps[0].t_impact_s;
  plant.Reset(t0, a.foot == walk::Foot::kLeft ? a : b, a.foot == walk::Foot::kLeft ? b : a);
  wholebody::WholeBodyWalker walker(model, lip, settings.walker, settings.qp, settings.wbc_solver);
  walker.Reset(plant);
  const double eta = lip.eta();
  const double t_end = t0 + config.ticks * config.control_period_s;
  const double dzx = config.robot.d_zx_m, dzy = config.robot.d_zy_m;
  const Eigen::VectorXd& tau_max = model.torque_limits_nm();
  result.landings.reserve(std::max(nominal.size(), controller.plan().size()) + 8);

  double fell_at = std::numeric_limits<double>::quiet_NaN();
  ContactReading contacts = plant.ReadContacts();
  const auto wall_start = std::chrono::steady_clock::now();
  control::ControlCommand command;
  for (int k = 0; k < config.ticks && std::isnan(fell_at); ++k) {
    const double t = plant.t_s();
    RecordSkeleton(plant, &result.skeleton);
    control::PlantState state;
    state.t_s = t;
    const Eigen::Vector3d c = plant.com(), cdot = plant.com_velocity();
    state.com = c.head<2>();
    state.com_velocity = cdot.head<2>();
    state.zmp = contacts.cop_valid ? contacts.cop : state.com;  // measured CoP
    state.dcm = state.com + state.com_velocity / eta;
    state.swing = walker.SwingState(plant);
    command = control::ControlCommand();
    double* row = result.log.AppendRow('D', "", "", false);
    controller.Step(state, &command, row + sim::SimulationLog::kNumColumns);
    if (!command.zmp.allFinite() || !command.zmp_velocity.allFinite()) {
      throw std::runtime_error("controller '" + controller.name() +
                               "' commanded a non-finite ZMP at t = " + std::to_string(t) + " s");
    }
    walker.SetCommand(plant, command, controller.plan());
    const walk::FootstepPlan& plan = controller.plan();
    const walk::SupportPhase phase = walk::PhaseAt(plan, t);
    const walk::ConvexPolygon support = walk::SupportPolygonOf(plan, phase, dzx, dzy);
    const Eigen::Vector2d zmp_end = command.zmp + config.control_period_s * command.zmp_velocity;
    const double violation = std::max({0.0, walk::SignedDistance(support, command.zmp),
                                       walk::SignedDistance(support, zmp_end)});
    const control::SwingFootState swing = state.swing;

    // Physics ticks.
    Eigen::Vector2d push_sum = Eigen::Vector2d::Zero();
    double wbc_time_sum = 0, torque_ratio = 0, slip = 0, com_acc_error = 0;
    int wbc_failures = 0;
    std::array<Eigen::Vector2d, 2> stance_start;
    const wholebody::ContactSet set_start = walker.contacts();
    for (int f = 0; f < 2; ++f) {
      stance_start[f] = plant.foot_pose(humanoid::FootOfIndex(f))
                            .position.head<2>();
    }
    for (int i = 0; i < substeps; ++i) {
      const wholebody::PhysicsTick tick = walker.Tick(plant, controller.plan(), contacts);
      if (wholebody_observer) {
        wholebody_observer(k, i, plant.t_s(), tick.contacts, walker.last_problem(),
                           walker.last_solution());
      }
      ++mb.wbc_solves;
      wbc_times_us.push_back(tick.solve_time_us);
      wbc_time_sum += tick.solve_time_us;
      if (!model::IsSuccess(tick.status)) {
        ++wbc_failures;
        ++mb.wbc_failures;
        if (mb.first_wbc_failure.empty()) {
          mb.first_wbc_failure = std::string(model::ToString(tick.status)) + " at t = " +
                                 std::to_string(plant.t_s()) + " s (" +
                                 wholebody::ToString(tick.contacts) + " feet in contact)";
        }
      }
      if (tick.touchdown.happened) {
        const wholebody::Touchdown& td = tick.touchdown;
        sim::LandedFootstep l;
        l.index = td.step;
        l.commanded = td.commanded;
        l.foot = td.position;
        l.landed = td.position;
        l.reached = (td.position - td.commanded).norm() <= kMultibodyReachedTolerance_m;
        l.t_lift_off_s = td.t_lift_off_s;
        l.t_touch_down_s = td.t_s;
        l.swing_duration_s = td.t_s - td.t_lift_off_s;
        const walk::SwingLimits& lim = result.swing_limits;
        const Eigen::Vector2d d = (td.commanded - td.lift_off_position).cwiseAbs();
        l.needed_speed_mps = walk::RestToRestPeakSpeed(
            std::max(0.0, d.maxCoeff() - sim::kReachedTolerance_m), l.swing_duration_s,
            lim.max_acceleration_mps2);
        result.landings.push_back(l);
        mb.max_touchdown_position_error_m =
            std::max(mb.max_touchdown_position_error_m, (td.position - td.commanded).norm());
        mb.max_touchdown_time_error_s =
            std::max(mb.max_touchdown_time_error_s, std::abs(td.t_s - td.planned_t_s));
        if (td.position != controller.plan().steps[td.step].position) {
          controller.OnFootstepLanded(td.step, td.position);
        }
      }
      const Eigen::Vector2d push = pushes.ForceAt(plant.t_s());
      push_sum += push;
      const Eigen::VectorXd& tau = walker.torques();
      for (int j = 0; j < tau.size(); ++j) {
        torque_ratio = std::max(torque_ratio, std::abs(tau[j]) / tau_max[j]);
      }
      const Eigen::Vector2d wanted = walker.targets().com_acceleration.head<2>();
      plant.Step(tau, push);
      contacts = plant.ReadContacts();
      // What the CoM did over the step (Newton: the contact forces and the
      // push over the mass) against what the whole-body QP was asked for.
      const double acc_error =
          ((contacts.total_force_n.head<2>() + push) / lip.mass_kg - wanted).norm();
      com_acc_error += acc_error;
      com_acc_errors.push_back(acc_error);
      if (contacts.non_foot_contact) {
        fell_at = plant.t_s();
        mb.fell_reason = std::string("'") +
                         mj_id2name(model.mj(), mjOBJ_GEOM, contacts.non_foot_geom) +
                         "' touched the floor at t = " + std::to_string(plant.t_s()) + " s";
        break;
      }
      if (plant.torso_tilt_rad() * 180 / M_PI > kFallTiltDeg || !plant.com().allFinite()) {
        fell_at = plant.t_s();
        mb.fell_reason = "the torso tilted past " + std::to_string(kFallTiltDeg) +
                         " deg at t = " + std::to_string(plant.t_s()) + " s";
        break;
      }
    }
    // Slip: how far a sole that stood through the whole tick moved.
    const wholebody::ContactSet set_end = walker.contacts();
    for (int f = 0; f < 2; ++f) {
      const walk::Foot foot = humanoid::FootOfIndex(f);
      if (wholebody::InContact(set_start, foot) && wholebody::InContact(set_end, foot)) {
        slip = std::max(slip, (plant.foot_pose(foot).position.head<2>() - stance_start[f]).norm());
      }
    }
    const double tilt_deg = plant.torso_tilt_rad() * 180 / M_PI;

    row[sim::SimulationLog::kT] = t;
    row[sim::SimulationLog::kComX] = state.com.x();
    row[sim::SimulationLog::kComY] = state.com.y();
    row[sim::SimulationLog::kComdotX] = state.com_velocity.x();
    row[sim::SimulationLog::kComdotY] = state.com_velocity.y();
    row[sim::SimulationLog::kDcmX] = state.dcm.x();
    row[sim::SimulationLog::kDcmY] = state.dcm.y();
    row[sim::SimulationLog::kZmpCmdX] = command.zmp.x();
    row[sim::SimulationLog::kZmpCmdY] = command.zmp.y();
    row[sim::SimulationLog::kZmpX] = state.zmp.x();
    row[sim::SimulationLog::kZmpY] = state.zmp.y();
    row[sim::SimulationLog::kZmpViolationM] = violation;
    row[sim::SimulationLog::kPushX] = push_sum.x() / substeps;
    row[sim::SimulationLog::kPushY] = push_sum.y() / substeps;
    row[sim::SimulationLog::kSolveTimeUs] = command.solve_time_us;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    row[sim::SimulationLog::kSwingX] = swing.active ? swing.position.x() : nan;
    row[sim::SimulationLog::kSwingY] = swing.active ? swing.position.y() : nan;
    row[sim::SimulationLog::kSwingVx] = swing.active ? swing.velocity.x() : nan;
    row[sim::SimulationLog::kSwingVy] = swing.active ? swing.velocity.y() : nan;
    double* extra = row + sim::SimulationLog::kNumColumns + n_controller;
    extra[kCopX] = contacts.cop_valid ? contacts.cop.x() : nan;
    extra[kCopY] = contacts.cop_valid ? contacts.cop.y() : nan;
    extra[kContactForceN] = contacts.total_force_n.z();
    extra[kTorsoTiltDeg] = tilt_deg;
    extra[kTorqueRatioMax] = torque_ratio;
    extra[kFootSlipM] = slip;
    extra[kWbcTimeUs] = wbc_time_sum / substeps;
    extra[kWbcFailures] = wbc_failures;
    extra[kComAccelerationErrorMps2] = com_acc_error / substeps;
    result.log.SetRowLabels(result.log.rows() - 1, SupportLetter(plan, phase),
                            model::ToString(command.status), command.solver_status,
                            command.fallback);

    result.ticks = k + 1;
    result.max_zmp_violation_m = std::max(result.max_zmp_violation_m, violation);
    if (command.status != model::SolveStatus::kNotSolved) {
      solve_times_us.push_back(command.solve_time_us);
      if (!model::IsSuccess(command.status)) ++result.qp_failures;
    }
    if (command.fallback) ++result.fallback_ticks;
    mb.max_torque_ratio = std::max(mb.max_torque_ratio, torque_ratio);
    mb.max_torso_tilt_deg = std::max(mb.max_torso_tilt_deg, tilt_deg);
    mb.max_foot_slip_m = std::max(mb.max_foot_slip_m, slip);
    if (config.progress && (k + 1) % std::max(1, config.progress_every) == 0) {
      config.progress(plant.t_s(), t_end);
    }
  }
  RecordSkeleton(plant, &result.skeleton);  // the state after the last tick
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (config.progress) config.progress(plant.t_s(), t_end);

  sim::EndState end;
  end.t_s = plant.t_s();
  end.com = plant.com().head<2>();
  end.com_velocity = plant.com_velocity().head<2>();
  end.dcm = end.com + end.com_velocity / eta;
  if (std::isnan(fell_at) && !end.finite()) fell_at = end.t_s;

  result.executed = controller.plan();
  for (const sim::LandedFootstep& l : result.landings) {
    if (l.index < result.executed.size()) result.executed.steps[l.index].position = l.landed;
  }
  result.verdict = judge.Judge(result.log, result.executed, fell_at, result.landings,
                               result.ticks > 0 ? &end : nullptr);
  if (result.verdict.fell && !mb.fell_reason.empty()) {
    // The robot's reason, not the LIP judge's (which knows only the DCM).
    sim::Verdict& v = result.verdict;
    v.detail = "fell: " + mb.fell_reason;
    for (std::string* reason : {&v.capture_reason, &v.vrp_feasible_reason, &v.reachable_reason,
                                &v.recovered_strict_reason}) {
      *reason = v.detail;
    }
  }
  result.plan_change = sim::ComparePlans(nominal, result.executed);
  result.solve_time = sim::ComputeSolveTimeStats(solve_times_us);
  mb.wbc_time = sim::ComputeSolveTimeStats(wbc_times_us);
  mb.com_acc_error_median_mps2 = sim::Percentile(com_acc_errors, 50);
  mb.com_acc_error_p90_mps2 = sim::Percentile(com_acc_errors, 90);
  mb.com_acc_error_max_mps2 = sim::Percentile(com_acc_errors, 100);
  return result;
}

}  // namespace steplab::cli
