// Where `steplab simulate` gets the nominal footstep plan from: the footstep
// planner registers itself, in formulations/cli/plan_command.cc:
//
//   STEPLAB_REGISTER_PLAN_PROVIDER(footsteps_planner, PlanFromScenario);
//
// with walk::FootstepPlan PlanFromScenario(const scenario::Scenario&) reading
// scenario.planner (raw YAML) and scenario.walk. At most one provider.
#ifndef STEPLAB_CLI_PLAN_PROVIDER_H_
#define STEPLAB_CLI_PLAN_PROVIDER_H_

#include <functional>
#include <string>

#include "scenario/scenario.h"
#include "walk/footstep_plan.h"

namespace steplab::cli {

using PlanProvider = std::function<walk::FootstepPlan(const scenario::Scenario&)>;

// Throws std::invalid_argument when a provider is already registered.
void RegisterPlanProvider(const std::string& name, PlanProvider provider);
bool HasPlanProvider();
// The nominal plan of the scenario, checked (≥ 2 footsteps, finite values,
// impact times non-decreasing; std::runtime_error otherwise). Throws
// std::runtime_error when no provider is registered.
walk::FootstepPlan NominalPlan(const scenario::Scenario& scenario);
// The same checks on any plan; `what` names it in the message.
void CheckPlan(const walk::FootstepPlan& plan, const std::string& what);

struct PlanProviderRegistrar {
  PlanProviderRegistrar(const char* name, PlanProvider provider) {
    RegisterPlanProvider(name, std::move(provider));
  }
};

}  // namespace steplab::cli

#define STEPLAB_REGISTER_PLAN_PROVIDER(name, provider)                             \
  static const ::steplab::cli::PlanProviderRegistrar steplab_plan_provider_##name( \
      #name, provider)

#endif  // STEPLAB_CLI_PLAN_PROVIDER_H_
