#include "sim/simulation.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/solution.h"
#include "sim/plant.h"
#include "walk/support_polygon.h"

namespace steplab::sim {
namespace {

char SupportLetter(const walk::FootstepPlan& plan, const walk::SupportPhase& phase) {
  if (phase.double_support) return 'D';
  return walk::FootLetter(plan.steps[phase.stance].foot);
}

MultibodySimulator& RegisteredMultibodySimulator() {
  static MultibodySimulator simulator = nullptr;
  return simulator;
}

}  // namespace

void RegisterMultibodySimulator(MultibodySimulator simulator) {
  RegisteredMultibodySimulator() = simulator;
}

SimulationResult Simulate(const SimulationConfig& config, const walk::FootstepPlan& nominal,
                          Controller& controller) {
  if (config.plant == scenario::PlantMode::kMujoco) {
    if (RegisteredMultibodySimulator() == nullptr) {
      throw std::invalid_argument(
          "Simulate: plant 'mujoco' needs the multibody simulator (cli::EnableMultibodyPlant)");
    }
    return RegisteredMultibodySimulator()(config, nominal, controller);
  }
  if (config.ticks < 0) throw std::invalid_argument("Simulate: negative number of ticks");
  if (nominal.size() < 2) throw std::invalid_argument("Simulate: the plan needs 2 footsteps");
  SimulationResult result;
  result.nominal = nominal;
  result.pushes = config.pushes;

  const std::vector<std::string> extra = controller.LogColumns();
  const int n_extra = static_cast<int>(extra.size());
  result.log = SimulationLog(config.ticks, extra);
  std::vector<double> solve_times_us;
  solve_times_us.reserve(config.ticks);

  LipPlant plant(config.robot, config.plant, config.control_period_s,
                 lip::PushSchedule(config.pushes));
  const RecoveryJudge judge(config.robot, config.verdict);
  result.capture_distance_m = judge.capture_distance_m();
  result.vrp_tolerance_m = config.verdict.vrp_tolerance_m;
  result.swing_limits = walk::SwingLimitsOf(config.robot);
  const Eigen::Vector2d start = 0.5 * (nominal.steps[0].position + nominal.steps[1].position);
  const double t0 = nominal.steps[0].t_impact_s;
  plant.Reset(t0, start, Eigen::Vector2d::Zero(), start);
  const double t_end = t0 + config.ticks * config.control_period_s;

  const double dzx = config.robot.d_zx_m, dzy = config.robot.d_zy_m;
  const int max_footsteps = std::max(nominal.size(), controller.plan().size()) + 8;
  SwingFootModel swing(result.swing_limits, max_footsteps);
  swing.Reset(controller.plan());
  result.landings.reserve(max_footsteps);
  const bool teleport = config.plant == scenario::PlantMode::kIdeal;
  LandedFootstep landing;
  // Touch-down and lift-off at time t with the controller's current plan.
  const auto update_swing = [&](double t_s) {
    if (!swing.Update(controller.plan(), t_s, teleport, &landing)) return;
    result.landings.push_back(landing);
    if (landing.landed != controller.plan().steps[landing.index].position) {
      controller.OnFootstepLanded(landing.index, landing.landed);
    }
  };
  double fell_at = std::numeric_limits<double>::quiet_NaN();
  walk::ConvexPolygon last_support;  // of the last simulated tick
  const auto wall_start = std::chrono::steady_clock::now();
  ControlCommand command;
  for (int k = 0; k < config.ticks; ++k) {
    update_swing(plant.state().t_s);
    PlantState state = plant.state();
    state.swing = swing.state();
    command = ControlCommand();
    // The row is taken first so that the controller writes its columns into it.
    double* row = result.log.AppendRow('D', "", "", false);
    controller.Step(state, &command, n_extra > 0 ? row + SimulationLog::kNumColumns : nullptr);
    if (!command.zmp.allFinite() || !command.zmp_velocity.allFinite()) {
      throw std::runtime_error("controller '" + controller.name() +
                               "' commanded a non-finite ZMP at t = " + std::to_string(state.t_s) +
                               " s");
    }
    update_swing(state.t_s);  // a touch-down the controller moved to now
    const walk::FootstepPlan& plan = controller.plan();
    const walk::SupportPhase phase = walk::PhaseAt(plan, state.t_s);
    const walk::ConvexPolygon support = LandedSupportPolygon(plan, phase, swing, dzx, dzy);
    const SwingFootState foot = swing.state();  // during this tick
    const TickResult tick = plant.Step(command, support);
    swing.Advance(plan, config.control_period_s);

    row[SimulationLog::kT] = state.t_s;
    row[SimulationLog::kComX] = state.com.x();
    row[SimulationLog::kComY] = state.com.y();
    row[SimulationLog::kComdotX] = state.com_velocity.x();
    row[SimulationLog::kComdotY] = state.com_velocity.y();
    row[SimulationLog::kDcmX] = state.dcm.x();
    row[SimulationLog::kDcmY] = state.dcm.y();
    row[SimulationLog::kZmpCmdX] = command.zmp.x();
    row[SimulationLog::kZmpCmdY] = command.zmp.y();
    row[SimulationLog::kZmpX] = tick.zmp_begin.x();
    row[SimulationLog::kZmpY] = tick.zmp_begin.y();
    row[SimulationLog::kZmpViolationM] = tick.zmp_violation_m;
    row[SimulationLog::kPushX] = tick.mean_push_force_n.x();
    row[SimulationLog::kPushY] = tick.mean_push_force_n.y();
    row[SimulationLog::kSolveTimeUs] = command.solve_time_us;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    row[SimulationLog::kSwingX] = foot.active ? foot.position.x() : nan;
    row[SimulationLog::kSwingY] = foot.active ? foot.position.y() : nan;
    row[SimulationLog::kSwingVx] = foot.active ? foot.velocity.x() : nan;
    row[SimulationLog::kSwingVy] = foot.active ? foot.velocity.y() : nan;
    result.log.SetRowLabels(result.log.rows() - 1, SupportLetter(plan, phase),
                            model::ToString(command.status), command.solver_status,
                            command.fallback);

    result.ticks = k + 1;
    result.max_zmp_violation_m = std::max(result.max_zmp_violation_m, tick.zmp_violation_m);
    if (command.status != model::SolveStatus::kNotSolved) {
      solve_times_us.push_back(command.solve_time_us);
      if (!model::IsSuccess(command.status)) ++result.qp_failures;
    }
    if (command.fallback) ++result.fallback_ticks;
    last_support = support;
    const bool finite =
        state.com.allFinite() && state.com_velocity.allFinite() && state.dcm.allFinite();
    if (!finite || judge.Falls(state.dcm, support)) {
      fell_at = state.t_s;
      break;
    }
    if (config.progress && (k + 1) % std::max(1, config.progress_every) == 0) {
      config.progress(plant.state().t_s, t_end);
    }
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (config.progress) config.progress(plant.state().t_s, t_end);

  // The state after the last tick is judged like every tick's: a push in the
  // final tick, or a state that diverges in it, is not invisible.
  EndState end;
  end.t_s = plant.state().t_s;
  end.com = plant.state().com;
  end.com_velocity = plant.state().com_velocity;
  end.dcm = plant.state().dcm;
  if (std::isnan(fell_at) && result.ticks > 0 &&
      (!end.finite() || judge.Falls(end.dcm, last_support))) {
    fell_at = end.t_s;
  }

  result.executed = controller.plan();
  for (const LandedFootstep& l : result.landings) {
    if (l.index < result.executed.size()) result.executed.steps[l.index].position = l.landed;
  }
  result.verdict = judge.Judge(result.log, result.executed, fell_at, result.landings,
                               result.ticks > 0 ? &end : nullptr);
  result.plan_change = ComparePlans(nominal, result.executed);
  result.solve_time = ComputeSolveTimeStats(solve_times_us);
  return result;
}

}  // namespace steplab::sim
