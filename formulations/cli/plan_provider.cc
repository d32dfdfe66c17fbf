#include "cli/plan_provider.h"

#include <cmath>
#include <stdexcept>

#include "cli/builtins.h"

namespace steplab::cli {
namespace {

struct Slot {
  std::string name;
  PlanProvider provider;
};
Slot& TheProvider() {
  static Slot slot;
  return slot;
}

}  // namespace

void RegisterPlanProvider(const std::string& name, PlanProvider provider) {
  if (!provider) throw std::invalid_argument("RegisterPlanProvider: empty provider");
  if (TheProvider().provider) {
    throw std::invalid_argument("RegisterPlanProvider: '" + name + "' after '" +
                                TheProvider().name + "': only one plan provider is allowed");
  }
  TheProvider() = {name, std::move(provider)};
}

bool HasPlanProvider() {
  LinkBuiltins();
  return static_cast<bool>(TheProvider().provider);
}

void CheckPlan(const walk::FootstepPlan& plan, const std::string& what) {
  if (plan.size() < 2) throw std::runtime_error(what + ": fewer than 2 footsteps");
  if (!(plan.double_support_fraction >= 0 && plan.double_support_fraction < 0.5)) {
    throw std::runtime_error(what + ": double_support_fraction outside [0, 0.5)");
  }
  for (int j = 0; j < plan.size(); ++j) {
    const walk::Footstep& s = plan.steps[j];
    if (!s.position.allFinite() || !std::isfinite(s.yaw_rad) || !std::isfinite(s.t_impact_s)) {
      throw std::runtime_error(what + ": footstep " + std::to_string(j) + " is not finite");
    }
    if (j > 0 && s.t_impact_s < plan.steps[j - 1].t_impact_s) {
      throw std::runtime_error(what + ": impact times decrease at footstep " +
                               std::to_string(j));
    }
  }
}

walk::FootstepPlan NominalPlan(const scenario::Scenario& scenario) {
  LinkBuiltins();
  if (!HasPlanProvider()) {
    throw std::runtime_error(
        "no footstep planner is built into this steplab (nothing registered with "
        "STEPLAB_REGISTER_PLAN_PROVIDER), so there is no nominal plan to simulate");
  }
  walk::FootstepPlan plan = TheProvider().provider(scenario);
  CheckPlan(plan, "nominal plan from '" + TheProvider().name + "'");
  return plan;
}

}  // namespace steplab::cli
