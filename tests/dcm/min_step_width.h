// A minimum step width as a user constraint of the step adapter (the tests'
// copy of examples/dcm_step_adapter's; tests/install/downstream has its own,
// against the installed headers): the landing foot's lateral distance from
// the support foot, in the support foot's frame and signed by side, is at
// least w_min, i.e. r_T,y ≥ w_min for a left landing foot and −r_T,y ≥ w_min
// for a right one (r_T the adapter's "next_step_zmp", stance frame).
#ifndef STEPLAB_TESTS_DCM_MIN_STEP_WIDTH_H_
#define STEPLAB_TESTS_DCM_MIN_STEP_WIDTH_H_

#include <cmath>

#include "dcm/dcm_controller.h"
#include "model/problem.h"
#include "walk/footstep_plan.h"

namespace steplab::dcm::testing {

// One row [0 1]·r_T over the adapter's step block, added once; the hook sets
// its bounds from the tick's landing side (no allocation: the row is held by
// pointer, no lookup by name). Returns the row.
inline model::LinearConstraint* AddMinStepWidth(DcmController* controller, double w_min_m) {
  StepAdapter& adapter = *controller->step_adapter();
  model::SparseMatrix row(1, 2);
  row.insert(0, 1) = 1.0;  // r_T,y [m]
  row.makeCompressed();
  model::LinearConstraint* width = &adapter.problem().AddLinearConstraint(
      "min_step_width", {adapter.step_block()}, row, Eigen::VectorXd::Constant(1, -model::kInfinity),
      Eigen::VectorXd::Constant(1, model::kInfinity));
  controller->SetTickHook([width, w_min_m](const DcmController& c, model::Problem&) {
    const bool left = c.adapter_tick().landing_foot == walk::Foot::kLeft;
    width->mutable_lower()(0) = left ? w_min_m : -model::kInfinity;
    width->mutable_upper()(0) = left ? model::kInfinity : -w_min_m;
  });
  return width;
}

// Footstep j's lateral distance from footstep j−1 in j−1's frame, positive
// towards j's side (left: +y) [m].
inline double StepWidth(const walk::FootstepPlan& plan, int j) {
  const walk::Footstep& s = plan.steps[j - 1];
  const Eigen::Vector2d d = plan.steps[j].position - s.position;
  const double lateral = -std::sin(s.yaw_rad) * d.x() + std::cos(s.yaw_rad) * d.y();
  return plan.steps[j].foot == walk::Foot::kLeft ? lateral : -lateral;
}

}  // namespace steplab::dcm::testing

#endif  // STEPLAB_TESTS_DCM_MIN_STEP_WIDTH_H_
