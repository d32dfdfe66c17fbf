// What the `steplab simulate` flags override (each optional: absent means
// "as the scenario file says"). Plant and push flags are applied to the
// scenario (ApplyOverrides, sim/run.h); the controller flags are passed to
// the controller factory (cli/controller_registry.h), which validates them.
#ifndef STEPLAB_SIM_SIMULATE_OVERRIDES_H_
#define STEPLAB_SIM_SIMULATE_OVERRIDES_H_

#include <optional>
#include <string>

namespace steplab::sim {

struct SimulateOverrides {
  std::string controller;                    // --controller (required)
  std::optional<std::string> tail;           // --tail truncated|periodic|anticipative
  std::optional<std::string> solver;         // --solver NAME
  std::optional<double> horizon_s;           // --horizon SECONDS (IS-MPC T_c)
  std::optional<double> preview_s;           // --preview SECONDS (IS-MPC T_p)
  std::optional<std::string> formulation;    // --formulation condensed|sparse
  std::optional<bool> timing_adaptation;     // --timing-adaptation on|off
  std::optional<std::string> plant;          // --plant ideal|physical
  std::optional<double> push_force_n;        // --push-force N (magnitude)
  std::optional<std::string> push_direction; // --push-direction x|y|DEGREES
  std::optional<int> push_step;              // --push-step K
  std::optional<double> push_offset_s;       // --push-offset S
  std::optional<double> push_duration_s;     // --push-duration S
};

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_SIMULATE_OVERRIDES_H_
