#include "sim/run.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "scenario/input_error.h"
#include "sim/qp_observer.h"

namespace steplab::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void FlagError(const std::string& flag, const std::string& expected,
                            const std::string& got) {
  throw scenario::InputError("command line: " + flag + ": expected " + expected + ", got " + got);
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// The unit vector at `degrees` from +x, exact on the axes.
Eigen::Vector2d Direction(double degrees) {
  const double d = std::fmod(std::fmod(degrees, 360.0) + 360.0, 360.0);
  if (d == 0.0) return {1, 0};
  if (d == 90.0) return {0, 1};
  if (d == 180.0) return {-1, 0};
  if (d == 270.0) return {0, -1};
  return {std::cos(d * kPi / 180.0), std::sin(d * kPi / 180.0)};
}

double ParseDirectionDegrees(const std::string& text) {
  if (text == "x") return 0.0;
  if (text == "y") return 90.0;
  const std::string expected = "x, y or an angle in degrees from +x";
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    FlagError("--push-direction", expected, "'" + text + "'");
  }
  if (used != text.size() || !std::isfinite(v)) {
    FlagError("--push-direction", expected, "'" + text + "'");
  }
  return v;
}

void CheckPositiveSeconds(const std::optional<double>& v, const std::string& flag) {
  if (v && !(std::isfinite(*v) && *v > 0)) FlagError(flag, "a number of seconds > 0", Num(*v));
}

std::optional<std::string> SectionString(const scenario::Scenario& s, const std::string& name,
                                         const std::string& key) {
  const YAML::Node section = s.ControllerSection(name);
  if (!section.IsMap()) return std::nullopt;
  const YAML::Node v = section[key];
  if (v && v.IsScalar()) return v.Scalar();
  return std::nullopt;
}

}  // namespace

std::string DirectionName(const Eigen::Vector2d& f) {
  if (f.y() == 0.0 && f.x() >= 0.0) return "x";
  if (f.x() == 0.0 && f.y() > 0.0) return "y";
  double deg = std::atan2(f.y(), f.x()) * 180.0 / kPi;
  if (deg < 0) deg += 360.0;
  return Num(deg);
}

void ApplyOverrides(const SimulateOverrides& flags, scenario::Scenario* s) {
  if (flags.plant) {
    if (*flags.plant != "ideal" && *flags.plant != "physical" && *flags.plant != "mujoco") {
      FlagError("--plant", scenario::PlantModeNames(), "'" + *flags.plant + "'");
    }
    s->plant = scenario::ParsePlantMode(*flags.plant);
  }
  CheckPositiveSeconds(flags.horizon_s, "--horizon");
  CheckPositiveSeconds(flags.preview_s, "--preview");
  if (flags.push_duration_s &&
      !(std::isfinite(*flags.push_duration_s) && *flags.push_duration_s > 0 &&
        *flags.push_duration_s <= scenario::kMaxPushDurationS)) {
    FlagError("--push-duration",
              "a number of seconds in (0, " + Num(scenario::kMaxPushDurationS) + "]",
              Num(*flags.push_duration_s));
  }

  const bool any_push = flags.push_force_n || flags.push_direction || flags.push_step ||
                        flags.push_offset_s || flags.push_duration_s;
  if (any_push) {
    const lip::Push* base = s->pushes.empty() ? nullptr : &s->pushes[0];
    const std::string none = "nothing (the scenario has no push to take it from)";
    lip::Push p;
    // Each given flag is checked first, then what is missing.
    std::optional<double> direction_deg;
    if (flags.push_direction) direction_deg = ParseDirectionDegrees(*flags.push_direction);
    const std::string offset_range =
        "a number of seconds in [0, " + Num(scenario::kMaxPushOffsetS) + "]";
    if (flags.push_offset_s && !(std::isfinite(*flags.push_offset_s) && *flags.push_offset_s >= 0 &&
                                 *flags.push_offset_s <= scenario::kMaxPushOffsetS)) {
      FlagError("--push-offset", offset_range, Num(*flags.push_offset_s));
    }
    double magnitude = 0;
    if (flags.push_force_n) {
      magnitude = *flags.push_force_n;
      if (!(std::isfinite(magnitude) && magnitude >= 0 && magnitude <= scenario::kMaxPushForceN)) {
        FlagError("--push-force",
                  "a force magnitude in [0, " + Num(scenario::kMaxPushForceN) + "] N",
                  Num(magnitude));
      }
    } else if (base) {
      magnitude = base->force_n.norm();
    } else {
      FlagError("--push-force", "a force magnitude in N", none);
    }
    Eigen::Vector2d direction(1, 0);
    if (direction_deg) {
      direction = Direction(*direction_deg);
    } else if (base && base->force_n.norm() > 0) {
      direction = base->force_n / base->force_n.norm();
    }
    p.force_n = magnitude * direction;

    if (flags.push_step) {
      const int k = *flags.push_step;
      const int last = s->walk.steps > 0 ? s->walk.steps + 1 : scenario::kMaxPushStep;
      if (k < 2 || k > last) {
        FlagError("--push-step",
                  "a footstep of the walk, in [2, " +
                      (s->walk.steps > 0 ? std::to_string(last) : std::string("...")) +
                      "] (footsteps 0 and 1 are the initial feet)",
                  std::to_string(k));
      }
      p.start = lip::Push::Start::kStepOffset;
      p.step = k;
      p.offset_s = flags.push_offset_s ? *flags.push_offset_s
                   : (base && base->start == lip::Push::Start::kStepOffset) ? base->offset_s
                                                                            : 0.0;
    } else if (base && base->start == lip::Push::Start::kStepOffset) {
      p.start = lip::Push::Start::kStepOffset;
      p.step = base->step;
      p.offset_s = flags.push_offset_s ? *flags.push_offset_s : base->offset_s;
    } else if (base) {
      if (flags.push_offset_s) {
        FlagError("--push-offset", "--push-step with it (the scenario's push starts at an "
                  "absolute time)", Num(*flags.push_offset_s));
      }
      p.start = lip::Push::Start::kAbsolute;
      p.t_start_s = base->t_start_s;
    } else {
      FlagError("--push-step", "a footstep index K >= 2", none);
    }
    if (p.start == lip::Push::Start::kStepOffset &&
        !(std::isfinite(p.offset_s) && p.offset_s >= 0 &&
          p.offset_s <= scenario::kMaxPushOffsetS)) {
      FlagError("--push-offset", offset_range, Num(p.offset_s));
    }
    if (flags.push_duration_s) {
      p.duration_s = *flags.push_duration_s;
    } else if (base) {
      p.duration_s = base->duration_s;
    } else {
      FlagError("--push-duration",
                "a number of seconds in (0, " + Num(scenario::kMaxPushDurationS) + "]", none);
    }
    s->pushes = {p};
  }
  scenario::ValidateScenario(*s, "command line (with " + s->file + ")");
}

std::vector<lip::TimedPush> ResolvePushes(const scenario::Scenario& s,
                                          const walk::FootstepPlan& nominal,
                                          const SimulateOverrides& flags) {
  // Who set a push's start: a flag names itself, else the file's key.
  const bool from_flags = flags.push_force_n || flags.push_direction || flags.push_step ||
                          flags.push_offset_s || flags.push_duration_s;
  const auto error = [&](size_t i, const std::string& field, const char* flag,
                         const std::string& expected, const std::string& got) {
    const bool flag_set = flag == std::string("--push-step") ? flags.push_step.has_value()
                                                             : flags.push_offset_s.has_value();
    if (from_flags && flag_set) {
      throw scenario::InputError("command line (with " + s.file + "): " + flag + ": expected " +
                                 expected + ", got " + got);
    }
    throw scenario::InputError(s.file + ": pushes[" + std::to_string(i) + "]." + field +
                               ": expected " + expected + ", got " + got);
  };
  // The run: from the first footstep's impact for timing.ticks() periods.
  const double t_run_begin_s = nominal.size() > 0 ? nominal.steps[0].t_impact_s : 0.0;
  const double t_run_end_s = t_run_begin_s + s.timing.ticks() * s.timing.control_period_s;
  std::vector<lip::TimedPush> timed;
  for (size_t i = 0; i < s.pushes.size(); ++i) {
    const lip::Push& p = s.pushes[i];
    if (p.start == lip::Push::Start::kStepOffset && (p.step < 2 || p.step >= nominal.size())) {
      error(i, "step", "--push-step",
            "a footstep of the nominal plan, in [2, " + std::to_string(nominal.size() - 1) + "]",
            std::to_string(p.step));
    }
    timed.push_back(lip::ResolvePush(p, nominal));
    // A push that starts after the run is never applied: crediting it (the
    // summary, a verdict, a capability) would claim what was not tested.
    if (p.start == lip::Push::Start::kStepOffset && !(timed.back().t_begin_s < t_run_end_s)) {
      const double landed_s = nominal.steps[p.step - 1].t_impact_s;
      const bool offset_named = flags.push_offset_s.has_value() || !flags.push_step;
      error(i, offset_named ? "offset_s" : "step", offset_named ? "--push-offset" : "--push-step",
            "a push that starts before the end of the run at t = " + Num(t_run_end_s) +
                " s (footstep " + std::to_string(p.step - 1) + " lands at t = " + Num(landed_s) +
                " s, so offset_s < " + Num(t_run_end_s - landed_s) + " s)",
            "step " + std::to_string(p.step) + " + offset " + Num(p.offset_s) + " s = t " +
                Num(timed.back().t_begin_s) + " s");
    }
  }
  return timed;
}

SimulationConfig MakeSimulationConfig(const scenario::Scenario& s,
                                      const walk::FootstepPlan& nominal,
                                      const SimulateOverrides& flags) {
  SimulationConfig config;
  config.robot = s.robot;
  config.plant = s.plant;
  config.control_period_s = s.timing.control_period_s;
  config.ticks = s.timing.ticks();
  config.pushes = ResolvePushes(s, nominal, flags);
  config.verdict = s.verdict;
  config.mujoco = s.mujoco;
  config.scenario_file = s.file;
  return config;
}

RunReport RunWithController(const scenario::Scenario& s, const walk::FootstepPlan& nominal,
                            Controller& controller, const SimulateOverrides& flags,
                            const ProgressFn& progress) {
  RunReport report;
  report.scenario_file = s.file;
  report.scenario_name = std::filesystem::path(s.file).stem().string();
  report.controller = flags.controller.empty() ? controller.name() : flags.controller;
  report.tail = flags.tail ? flags.tail : SectionString(s, report.controller, "tail");
  report.solver = flags.solver ? flags.solver : SectionString(s, report.controller, "solver");
  report.plant = s.plant;

  SimulationConfig config = MakeSimulationConfig(s, nominal, flags);
  config.progress = progress;

  if (!s.pushes.empty()) {
    const lip::Push& p = s.pushes[0];
    report.push.force_n = p.force_n.norm();
    report.push.direction = DirectionName(p.force_n);
    if (p.start == lip::Push::Start::kStepOffset) {
      report.push.step = p.step;
      report.push.offset_s = p.offset_s;
    }
    report.push.duration_s = p.duration_s;
    report.push.t_start_s = config.pushes[0].t_begin_s;
  }
  report.result = Simulate(config, nominal, controller);
  return report;
}

RunReport RunBuiltController(const scenario::Scenario& s, const walk::FootstepPlan& nominal,
                             control::BuiltController& built, const SimulateOverrides& flags,
                             const QpObserver::OnQp& on_qp,
                             const QpObserver::BeforeTick& before_tick,
                             const ProgressFn& progress) {
  if (!built.controller) throw std::invalid_argument("RunBuiltController: no controller");
  if (!built.qp.available()) {
    if (on_qp) {
      throw std::invalid_argument("RunBuiltController: controller '" +
                                  built.controller->name() +
                                  "' shows no QP (BuiltController::qp)");
    }
    RunReport report;
    if (before_tick) {
      QpObserver observer(*built.controller, built.qp, {}, before_tick);
      report = RunWithController(s, nominal, observer, flags, progress);
    } else {
      report = RunWithController(s, nominal, *built.controller, flags, progress);
    }
    if (built.tail) report.tail = built.tail;  // the tail used, given or default
    if (built.formulation) report.formulation = built.formulation;
    return report;
  }
  // Which back-ends solve the QPs: a handful of names, kept without per-tick
  // allocation once seen (the names are static strings).
  std::vector<const char*> backends;
  backends.reserve(4);
  QpObserver observer(
      *built.controller, built.qp,
      [&backends, &on_qp](int tick, const PlantState& state, model::Problem& problem,
                          const model::Solution& solution) {
        if (on_qp) on_qp(tick, state, problem, solution);
        const char* b = solution.backend;
        if (b == nullptr || *b == '\0') return;
        for (const char* seen : backends) {
          if (std::strcmp(seen, b) == 0) return;
        }
        backends.push_back(b);
      },
      before_tick);
  RunReport report = RunWithController(s, nominal, observer, flags, progress);
  if (built.tail) report.tail = built.tail;  // the tail used, given or default
  if (built.formulation) report.formulation = built.formulation;
  if (built.qp.solver != nullptr) report.solver = built.qp.solver->name();
  for (const char* b : backends) report.solver_backends.emplace_back(b);
  std::sort(report.solver_backends.begin(), report.solver_backends.end());
  return report;
}

}  // namespace steplab::sim
