// Recording the QPs a controller solves along a closed-loop run, for
// benchmarking a formulation's QPs off-line (bench/ismpc, bench/step_adapter,
// docs/architecture.md "Recording QPs"): a model::Solver that forwards every
// call to the solver it wraps and, while `recording` is set, keeps a copy of
// the lowered QP (model::QpData, before the solve) and of the solution of
// each solve. Hand it to the controller in place of its solver; set `tick`
// from a QpObserver's before_tick (sim/qp_observer.h) to know which tick each
// record belongs to. Recording allocates (a copy per solve): not for
// real-time use; with `recording` off it only forwards.
#ifndef STEPLAB_SIM_RECORDING_SOLVER_H_
#define STEPLAB_SIM_RECORDING_SOLVER_H_

#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "model/problem.h"
#include "model/qp_data.h"
#include "model/solution.h"
#include "model/solver.h"

namespace steplab::sim {

// A QP as recorded at one solve: the lowered problem and the solver's answer.
struct RecordedQp {
  int tick = -1;  // closed-loop tick (RecordingSolver::tick at the solve)
  model::QpData qp;
  model::Solution solution;
};

class RecordingSolver : public model::Solver {
 public:
  // Throws std::invalid_argument for a null solver.
  explicit RecordingSolver(std::unique_ptr<model::Solver> inner) : inner_(std::move(inner)) {
    if (!inner_) throw std::invalid_argument("RecordingSolver: null solver");
  }
  const char* name() const override { return inner_->name(); }
  bool Supports(model::ProblemType type) const override { return inner_->Supports(type); }
  // Records only LP/QP problems (LowerToQp); an NLP is forwarded unrecorded.
  model::SolveStatus Solve(model::Problem& problem, model::Solution* solution) override {
    if (!recording || problem.type() == model::ProblemType::kNLP) {
      return inner_->Solve(problem, solution);
    }
    RecordedQp r;
    r.tick = tick;
    r.qp = problem.LowerToQp();
    const model::SolveStatus status = inner_->Solve(problem, solution);
    r.solution = *solution;
    records.push_back(std::move(r));
    return status;
  }
  bool SetWarmStartShift(const std::vector<int>& row_from,
                         const std::vector<int>& column_from) override {
    return inner_->SetWarmStartShift(row_from, column_from);
  }

  bool recording = false;
  int tick = -1;
  std::vector<RecordedQp> records;

 private:
  std::unique_ptr<model::Solver> inner_;
};

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_RECORDING_SOLVER_H_
