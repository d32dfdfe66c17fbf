// A controller seen through its QP: wraps a controller with the QP it shows
// (control/built_controller.h, as a factory builds it) and, around each
// control tick k (k = 0 the first), calls
//   before_tick(k, state)                 before the controller's Step (may
//                                         throw to stop the run),
//   on_qp(k, state, problem, solution)    after it, when the tick solved a QP
//                                         (command status not kNotSolved).
// sim::RunBuiltController (sim/run.h) runs every built controller through
// one: `steplab export-qp` writes the QPs out this way, the run summaries
// name the back-ends that answered, bench/ records QPs and counts ticks. The
// wrapper itself allocates nothing per tick (the callbacks may).
#ifndef STEPLAB_SIM_QP_OBSERVER_H_
#define STEPLAB_SIM_QP_OBSERVER_H_

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "model/problem.h"
#include "model/solution.h"
#include "control/built_controller.h"
#include "control/controller.h"

namespace steplab::sim {

class QpObserver : public Controller {
 public:
  using BeforeTick = std::function<void(int tick, const PlantState& state)>;
  using OnQp = std::function<void(int tick, const PlantState& state, model::Problem& problem,
                                  const model::Solution& solution)>;

  // `built` must outlive the observer. Throws std::invalid_argument when
  // on_qp is set and the controller shows no QP.
  QpObserver(BuiltController& built, OnQp on_qp, BeforeTick before_tick = {})
      : QpObserver(*built.controller, built.qp, std::move(on_qp), std::move(before_tick)) {}
  // The same for a controller and the QP it shows (`qp` may be empty when
  // on_qp is not set: a tick counter with before_tick only).
  QpObserver(Controller& inner, QpAccess qp, OnQp on_qp, BeforeTick before_tick = {})
      : inner_(inner), qp_(qp), on_qp_(std::move(on_qp)), before_tick_(std::move(before_tick)) {
    if (on_qp_ && !qp_.available()) {
      throw std::invalid_argument("QpObserver: controller '" + inner_.name() +
                                  "' shows no QP (BuiltController::qp)");
    }
  }

  std::string name() const override { return inner_.name(); }
  std::vector<std::string> LogColumns() const override { return inner_.LogColumns(); }
  void Step(const PlantState& state, ControlCommand* command, double* log_values) override {
    if (before_tick_) before_tick_(tick_, state);
    inner_.Step(state, command, log_values);
    if (on_qp_ && command->status != model::SolveStatus::kNotSolved) {
      on_qp_(tick_, state, *qp_.problem, *qp_.solution);
    }
    ++tick_;
  }
  const walk::FootstepPlan& plan() const override { return inner_.plan(); }
  void OnFootstepLanded(int step, const Eigen::Vector2d& position) override {
    inner_.OnFootstepLanded(step, position);
  }

  int ticks() const { return tick_; }  // ticks stepped so far

 private:
  Controller& inner_;
  QpAccess qp_;
  OnQp on_qp_;
  BeforeTick before_tick_;
  int tick_ = 0;
};

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_QP_OBSERVER_H_
