// A mathematical program written as named variable blocks, linear
// constraints, quadratic costs and nonlinear terms (ifopt / Drake style),
// built for MPC: the structure is declared once, values change every tick.
//
//   model::Problem p;
//   auto u = p.AddVariables("zmp_velocity", C);
//   p.AddQuadraticCost("effort", {u}, I, q);
//   auto& stability = p.AddLinearConstraint("stability", {u}, a_row, rhs, rhs);
//   ... each tick: stability.SetBounds(b, b);  (the reference is stable)
//
// Two views of the same problem serve the back-ends:
//  * LowerToQp(): the standard sparse QP (qp_data.h), for LP/QP problems;
//    rows = linear constraints in the order added, then the n variable bounds.
//  * The NLP view (Nlp* methods): objective, gradient, constraints g(x) =
//    [linear rows; nonlinear rows], sparse Jacobian and Lagrangian Hessian
//    with fixed structure, for Ipopt and other NLP solvers.
// Both allocate only when the structure changed since their last call.
#ifndef STEPLAB_MODEL_PROBLEM_H_
#define STEPLAB_MODEL_PROBLEM_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "model/linear_constraint.h"
#include "model/nonlinear_term.h"
#include "model/qp_data.h"
#include "model/quadratic_cost.h"
#include "model/solution.h"
#include "model/variable_block.h"

namespace steplab::model {

enum class ProblemType { kLP, kQP, kNLP };
const char* ToString(ProblemType type);

class Problem {
 public:
  Problem();
  ~Problem();
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;

  // ---- variables -------------------------------------------------------
  // Bounds default to ±infinity and initial values to 0. Names are unique.
  // Throws std::invalid_argument on a bad size, a duplicate name, NaN, or
  // lower > upper.
  BlockId AddVariables(const std::string& name, int size);
  BlockId AddVariables(const std::string& name, int size,
                       const Eigen::VectorXd& lower,
                       const Eigen::VectorXd& upper,
                       const Eigen::VectorXd& initial);
  int num_blocks() const { return static_cast<int>(blocks_.size()); }
  int num_variables() const { return num_variables_; }
  const VariableBlock& block(BlockId id) const;
  BlockId block_id(const std::string& name) const;  // throws if unknown
  // Value updates (no structure change; any contiguous vector, no copy).
  void SetVariableBounds(BlockId id, const Eigen::Ref<const Eigen::VectorXd>& lower,
                         const Eigen::Ref<const Eigen::VectorXd>& upper);
  void SetInitialValues(BlockId id, const Eigen::Ref<const Eigen::VectorXd>& initial);

  // ---- terms -----------------------------------------------------------
  // A's columns (P's rows and columns, q's entries) follow the blocks in the
  // order listed: the local space x_local = [x_b0; x_b1; ...].
  LinearConstraint& AddLinearConstraint(const std::string& name,
                                        const std::vector<BlockId>& blocks,
                                        const SparseMatrix& A,
                                        const Eigen::VectorXd& lower,
                                        const Eigen::VectorXd& upper);
  QuadraticCost& AddQuadraticCost(const std::string& name,
                                  const std::vector<BlockId>& blocks,
                                  const SparseMatrix& P_upper,
                                  const Eigen::VectorXd& q, double c = 0.0);
  void AddNonlinearConstraint(std::shared_ptr<NonlinearConstraint> term);
  void AddNonlinearCost(std::shared_ptr<NonlinearCost> term);

  // Lookups by name (a linear search; the name's string may allocate: keep
  // the reference AddLinearConstraint / AddQuadraticCost returned instead of
  // looking a term up every tick, its address is stable). The non-const
  // ones throw std::invalid_argument for an unknown name and
  // std::logic_error for a sealed term (below); the const ones read any.
  LinearConstraint& linear_constraint(const std::string& name);
  QuadraticCost& quadratic_cost(const std::string& name);
  const LinearConstraint& linear_constraint(const std::string& name) const;
  const QuadraticCost& quadratic_cost(const std::string& name) const;

  // ---- ownership -------------------------------------------------------
  // Marks every linear constraint and quadratic cost present and not yet
  // sealed as owned by `owner` (e.g. "the IS-MPC formulation (IsmpcProblem)").
  // A formulation calls it after building its terms: it keeps its own
  // pointers and writes their values every tick; anyone else gets them only
  // read-only (the const lookups, the index accessors), so that a user term
  // added later cannot be confused with, or overwrite, the formulation's.
  // Terms added after the call are not sealed (they are the user's).
  void SealTerms(const std::string& owner);
  // Seals one term of this problem (throws std::invalid_argument if it is
  // not one, std::logic_error if it is sealed already).
  void SealTerm(const LinearConstraint& term, const std::string& owner);
  int num_linear_constraints() const { return static_cast<int>(linear_.size()); }
  const LinearConstraint& linear_constraint(int i) const { return *linear_[i]; }
  int num_quadratic_costs() const { return static_cast<int>(costs_.size()); }
  const QuadraticCost& quadratic_cost(int i) const { return *costs_[i]; }
  int num_nonlinear_constraints() const { return static_cast<int>(nl_constraints_.size()); }
  const NonlinearConstraint& nonlinear_constraint(int i) const { return *nl_constraints_[i]; }
  int num_nonlinear_costs() const { return static_cast<int>(nl_costs_.size()); }
  const NonlinearCost& nonlinear_cost(int i) const { return *nl_costs_[i]; }

  // First row of a linear constraint in the lowered A / NLP g, and in total.
  int linear_row_offset(const std::string& name) const;
  int num_linear_rows() const;
  int num_nonlinear_rows() const;

  ProblemType type() const;
  // Changes (increases) with every change of structure: a block or term
  // added. Values are drawn from a process-wide counter, so no two problems
  // share a version. Solvers compare it to decide whether to set up again.
  std::uint64_t structure_version() const { return structure_version_; }

  // ---- the QP view (type() is kLP or kQP; throws std::logic_error else) --
  // After the first call for a structure, copies into the lowered QP only
  // what the terms marked changed since the last call (see "change tracking"
  // in linear_constraint.h): a term whose values are untouched costs nothing.
  // The result equals a full lowering bit for bit (summed P entries are
  // re-summed in term order whenever one of their terms changed).
  const QpData& LowerToQp();

  // ---- the NLP view (any type) -----------------------------------------
  int nlp_num_rows() const { return num_linear_rows() + num_nonlinear_rows(); }
  void NlpVariableBounds(double* lower, double* upper) const;
  void NlpRowBounds(double* lower, double* upper) const;
  void NlpInitialPoint(double* x) const;
  double NlpObjective(const double* x);
  void NlpGradient(const double* x, double* gradient);
  void NlpConstraints(const double* x, double* g);
  int NlpJacobianNonZeros();
  void NlpJacobianStructure(int* rows, int* cols);
  void NlpJacobianValues(const double* x, double* values);
  // Exact Hessian available: no nonlinear term without one.
  bool NlpHasExactHessian() const;
  // Lower triangle (row ≥ col) of ∇²(σ f + Σ λ_i g_i), Ipopt's convention.
  int NlpHessianNonZeros();
  void NlpHessianStructure(int* rows, int* cols);
  void NlpHessianValues(const double* x, double obj_factor,
                        const double* lambda, double* values);

 private:
  struct NlpLayout;
  void CheckBlocks(const std::vector<BlockId>& blocks,
                   std::vector<int>* block_columns, int* local_size) const;
  void BuildQpStructure();
  void RefreshQpValues(bool all);
  void BuildNlpLayout();
  void GatherLocal(const double* x, const std::vector<BlockId>& blocks,
                   Eigen::VectorXd* x_local) const;

  std::vector<VariableBlock> blocks_;
  int num_variables_ = 0;
  std::vector<std::unique_ptr<LinearConstraint>> linear_;
  std::vector<std::unique_ptr<QuadraticCost>> costs_;
  std::vector<std::shared_ptr<NonlinearConstraint>> nl_constraints_;
  std::vector<std::shared_ptr<NonlinearCost>> nl_costs_;
  std::uint64_t structure_version_ = 0;

  // Lowered QP and the maps from term values to its value arrays.
  QpData qp_;
  std::uint64_t qp_version_ = ~std::uint64_t{0};
  // Consecutive term nonzeros [k, k + length) going to consecutive lowered
  // ones from `slot` on: copied as blocks (a term's column is one run of a
  // lowered column when its blocks are listed in offset order).
  struct Run {
    int k, slot, length;
  };
  std::vector<int> qp_A_map_;  // term nonzero -> lowered nonzero (one-to-one)
  std::vector<Run> qp_A_runs_;
  std::vector<int> qp_A_runs_begin_;  // constraint i: runs [begin[i], begin[i + 1])
  // P: a lowered entry only one cost nonzero maps to is a copy of it; one
  // several map to (costs overlapping on a block) is their sum in cost order.
  struct CostLowering {
    std::vector<Run> own;  // the cost's nonzeros with a lowered entry of their own
    bool shares = false;   // some nonzero sums into a shared lowered entry
  };
  std::vector<CostLowering> qp_P_costs_;
  std::vector<int> qp_P_shared_slot_;   // shared lowered entries
  std::vector<int> qp_P_shared_begin_;  // their sources: [begin[s], begin[s + 1])
  std::vector<int> qp_P_shared_cost_, qp_P_shared_k_;  // cost index, nonzero
  bool qp_variable_bounds_changed_ = true;  // SetVariableBounds since LowerToQp

  std::unique_ptr<NlpLayout> nlp_;
};

// The values of a named block in a solution (a view into solution.x).
Eigen::Ref<const Eigen::VectorXd> BlockValue(const Problem& problem,
                                             const Solution& solution,
                                             const std::string& name);

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_PROBLEM_H_
