// Settings of the IS-MPC gait generator [IS-MPC] (formulations.md §2, §4),
// read from a scenario's `controller.ismpc:` section. Defaults follow the
// IS-MPC paper's HRP-4 set-up (δ = 0.01 s, T_c = 1.6 s, T_p = 3.2 s,
// anticipative tail) with β chosen so that the nominal walk keeps the
// footsteps on the plan (docs/ismpc.md).
#ifndef STEPLAB_ISMPC_ISMPC_SETTINGS_H_
#define STEPLAB_ISMPC_ISMPC_SETTINGS_H_

#include <yaml-cpp/yaml.h>

#include <string>

#include "model/solver_options.h"
#include "scenario/yaml_reader.h"

namespace steplab::ismpc {

// The conjectured ZMP velocities beyond the control horizon (tail.h).
enum class TailKind { kTruncated, kPeriodic, kAnticipative };
// How the QP is written (ismpc_problem.h); all three have the same minimiser:
//  condensed = ZMP velocities and footsteps only, as in the paper;
//  sparse    = the ZMP samples are variables too and the ZMP integration is
//              an equality constraint;
//  offset    = the ZMP offsets from the moving box centre, in the box frame,
//              and the footsteps: the ZMP box constraints are variable bounds
//              and the velocities are differences of the ZMP samples.
enum class Formulation { kCondensed, kSparse, kOffset };
// What the anticipative tail assumes after the preview horizon T_p.
enum class Residual { kTruncated, kPeriodic };

const char* ToString(TailKind tail);
const char* ToString(Formulation formulation);
const char* ToString(Residual residual);
// Throw std::invalid_argument naming the accepted values.
TailKind ParseTailKind(const std::string& text);
Formulation ParseFormulation(const std::string& text);
// The accepted formulation names, "condensed|sparse|offset" (for help texts
// and error messages), and a one-line description of each for --help.
const char* FormulationChoices();
const char* FormulationHelp();
Residual ParseResidual(const std::string& text);

enum class ZmpState { kAuto, kMeasured, kCommanded };
const char* ToString(ZmpState z);
ZmpState ParseZmpState(const std::string& text);  // throws std::invalid_argument

struct IsmpcSettings {
  TailKind tail = TailKind::kAnticipative;
  double horizon_s = 1.6;    // T_c, control horizon
  double preview_s = 3.2;    // T_p ≥ T_c, preview horizon (anticipative tail)
  double sampling_s = 0.01;  // δ; must equal the plant's control period
  // Weight of the footstep deviation in the cost (β, [1/s²]: the effort term
  // is in (m/s)², the footstep term in m²).
  double beta = 1e7;
  // Same minimiser in every formulation; offset (the ZMP box as variable
  // bounds) is the fastest with pdas, the solver `auto` picks for it.
  Formulation formulation = Formulation::kOffset;
  Residual residual = Residual::kTruncated;
  // [TIMING]: shorten the current step when x_u leaves the feasibility
  // region or comes within timing_margin_m of its bounds.
  bool timing_adaptation = true;
  double timing_margin_m = 0.0;
  // Plan only footsteps the swing foot can reach (step_reach.h): the first
  // adaptable footstep's kinematic box is intersected with the swing foot's
  // reach, and the timing adaptation does not shorten a step below the time
  // the swing foot needs. Not in [IS-MPC] (false = the paper's constraints).
  bool swing_reach = true;
  // The ZMP the QP starts from (the ZMP is a state of the ZMP-velocity LIP):
  //  kMeasured:  the plant's (on the LIP plants the applied ZMP, exact);
  //  kCommanded: the end of the previous tick's command (the model's own
  //              state), the measured one only at the first tick;
  //  kAuto:      kCommanded on the multibody plant, whose measured centre of
  //              pressure also carries the rate of change of the angular
  //              momentum the LIP does not model (docs/humanoid.md), else
  //              kMeasured; resolved by the controller factory.
  ZmpState zmp_state = ZmpState::kAuto;
  std::string solver = "auto";          // solvers/registry.h name
  model::SolverOptions solver_options;  // passed to the solver as given

  int control_samples() const;  // C = round(T_c / δ)
  int preview_samples() const;  // P = round(T_p / δ)
};

// Throws scenario::InputError ("<where>: <key>: expected ...") when a value
// is out of range or T_p < T_c, or the horizons are not multiples of δ.
void ValidateIsmpcSettings(const IsmpcSettings& settings, const std::string& where);

// Reads `controller.ismpc:` (all keys optional):
//   tail: truncated|periodic|anticipative   horizon: T_c [s]   preview: T_p [s]
//   sampling_time: δ [s]   beta: β   formulation: condensed|sparse|offset
//   residual: truncated|periodic   timing_adaptation: bool   timing_margin: [m]
//   swing_reach: bool   zmp_state: auto|measured|commanded
//   solver: name   solver_options: {name: value, ...}
// `section` is the raw mapping the reader reads (for solver_options, whose
// names belong to the solver and are checked by it). Calls reader.Finish().
IsmpcSettings ParseIsmpcSettings(scenario::YamlReader& reader,
                                 const YAML::Node& section = YAML::Node());

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_ISMPC_SETTINGS_H_
