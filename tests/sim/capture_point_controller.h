// A small controller for the plant tests: it drives the DCM to the centre of
// the current support polygon, ξ̇ = −k(ξ − c), by commanding the ZMP
// z = ξ + (k/η)(ξ − c) (constant over the tick). It never changes its plan.
#ifndef STEPLAB_TESTS_SIM_CAPTURE_POINT_CONTROLLER_H_
#define STEPLAB_TESTS_SIM_CAPTURE_POINT_CONTROLLER_H_

#include <string>
#include <vector>

#include "control/controller.h"
#include "walk/footstep_plan.h"
#include "walk/support_polygon.h"

namespace steplab::sim::testing {

class CapturePointController : public Controller {
 public:
  CapturePointController(walk::FootstepPlan plan, double eta, double gain, double d_x_m,
                         double d_y_m)
      : plan_(std::move(plan)), eta_(eta), gain_(gain), dx_(d_x_m), dy_(d_y_m) {}

  std::string name() const override { return "capture_point"; }
  std::vector<std::string> LogColumns() const override { return {"target_x", "target_y"}; }
  void Step(const PlantState& state, ControlCommand* command, double* log_values) override {
    const walk::ConvexPolygon support = walk::SupportPolygonAt(plan_, state.t_s, dx_, dy_);
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (int i = 0; i < support.size; ++i) centre += support.vertices[i];
    centre /= support.size;
    command->zmp = state.dcm + (gain_ / eta_) * (state.dcm - centre);
    command->zmp_velocity.setZero();
    command->status = model::SolveStatus::kSolved;
    command->solver_status = "closed_form";
    command->solve_time_us = 1.0 + state.t_s;  // a known, increasing sequence
    log_values[0] = centre.x();
    log_values[1] = centre.y();
  }
  const walk::FootstepPlan& plan() const override { return plan_; }

  walk::FootstepPlan& mutable_plan() { return plan_; }

 private:
  walk::FootstepPlan plan_;
  double eta_, gain_, dx_, dy_;
};

// Two feet side by side at x = 0, y = ±0.1, standing for ever.
inline walk::FootstepPlan StandingPlan() {
  walk::FootstepPlan plan;
  walk::Footstep right, left;
  right.foot = walk::Foot::kRight;
  right.position = {0.0, -0.1};
  left.foot = walk::Foot::kLeft;
  left.position = {0.0, 0.1};
  plan.steps = {right, left};
  return plan;
}

}  // namespace steplab::sim::testing

#endif  // STEPLAB_TESTS_SIM_CAPTURE_POINT_CONTROLLER_H_
