// A user's linear constraint over IS-MPC quantities (quantity.h), in any
// formulation:  lower ≤ Σ_t a_t q_t ≤ upper, one row per Row,
// lowered to a model::LinearConstraint  lower − e_0 ≤ A x ≤ upper − e_0
// whose A and e_0 (the rows' constants: the measured ZMP and CoM state, the
// data footsteps) are re-synced after every IsmpcProblem::Update.
//
//   auto& v = qp.AddParameter("v_max", 0.5);                     // [m/s]
//   qp.AddLinearConstraint("com_velocity_limit",
//       {ComVelocityAt(40, Axis::kX), ComVelocityAt(80, Axis::kX)},
//       Bound::Scaled(v, -Eigen::VectorXd::Ones(2)),
//       Bound::Scaled(v, Eigen::VectorXd::Ones(2)));
//   ... between ticks: v.Set(0.4);   // read by the next Update; no hook
//
// Made through IsmpcProblem::AddLinearConstraint (structure: at set-up).
// The lowered term is sealed (model::Problem::SealTerms): its values are
// the constraint's, not to be written through the Problem.
#ifndef STEPLAB_ISMPC_USER_CONSTRAINT_H_
#define STEPLAB_ISMPC_USER_CONSTRAINT_H_

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "ismpc/affine_expression.h"
#include "ismpc/parameter.h"
#include "ismpc/quantity.h"
#include "model/linear_constraint.h"
#include "model/problem.h"

namespace steplab::ismpc {

class Quantities;

struct QuantityTerm {
  double coefficient = 1.0;
  Quantity quantity;
};

// One row: Σ_t coefficient_t · quantity_t (e.g. a step width: 1·f_y,1 − 1·f_y,0).
struct Row {
  Row(const Quantity& q) : terms{{1.0, q}} {}  // NOLINT: a single quantity is a row
  Row(std::vector<QuantityTerm> t) : terms(std::move(t)) {}  // NOLINT
  std::vector<QuantityTerm> terms;
};

// A bound vector: constant + p·scale (p a Parameter, or none). ±infinity
// (model::kInfinity) in the constant leaves a row unbounded on that side.
struct Bound {
  Eigen::VectorXd constant;
  const Parameter* parameter = nullptr;
  Eigen::VectorXd scale;

  static Bound Fixed(Eigen::VectorXd values) { return {std::move(values), nullptr, {}}; }
  static Bound Scaled(const Parameter& p, Eigen::VectorXd scale) {
    Eigen::VectorXd zero = Eigen::VectorXd::Zero(scale.size());
    return {std::move(zero), &p, std::move(scale)};
  }
  static Bound Unbounded(int rows, double sign) {  // sign −1: lower, +1: upper
    return Fixed(Eigen::VectorXd::Constant(rows, sign * model::kInfinity));
  }
};

struct UserConstraintOptions {
  // A row over the ZMP (ZmpAt) restricts where the ZMP may be, which the
  // feasibility region and the step timing adaptation do not see: refused
  // (std::invalid_argument) unless this is set, declaring the constraint
  // outside IS-MPC's stability theory. Use IsmpcController::RestrictZmpRegion
  // for a ZMP margin instead (docs/ismpc.md, "Which user terms the theory covers").
  bool outside_stability_theory = false;
};

class UserConstraint {
 public:
  // See IsmpcProblem::AddLinearConstraint.
  UserConstraint(const std::string& name, const std::vector<Row>& rows, Bound lower, Bound upper,
                 const UserConstraintOptions& options, Quantities* quantities,
                 model::Problem* problem);

  const std::string& name() const { return term_->name(); }
  int rows() const { return static_cast<int>(row_begin_.size()) - 1; }
  const model::LinearConstraint& term() const { return *term_; }
  const UserConstraintOptions& options() const { return options_; }

  // Row r's value Σ a_t q_t at a point x of the problem (after the Sync of
  // the tick x solves). No allocation.
  double RowValue(int r, const Eigen::Ref<const Eigen::VectorXd>& x) const;
  // The bounds on the quantities this tick, constant + p·scale.
  double lower(int r) const { return BoundValue(lower_, r); }
  double upper(int r) const { return BoundValue(upper_, r); }

  // Writes the shifted bounds from the quantities' current constants and the
  // parameters' values, and A from the quantities' coefficients when
  // `coefficients` (the quantities were just refreshed) or it was never
  // written. IsmpcProblem calls Sync(true) after every Update and
  // Sync(false) from SyncUserTerms (a parameter changed: A is current). No
  // allocation.
  void Sync(bool coefficients);

 private:
  static double BoundValue(const Bound& b, int r) {
    return b.parameter ? b.constant[r] + b.parameter->value() * b.scale[r] : b.constant[r];
  }

  model::LinearConstraint* term_ = nullptr;
  UserConstraintOptions options_;
  Bound lower_, upper_;
  // Row r's terms [row_begin[r], row_begin[r + 1]): expression, coefficient,
  // and where each of the expression's columns goes in A's value array.
  std::vector<int> row_begin_;
  std::vector<const AffineExpression*> expressions_;
  std::vector<double> coefficients_;
  std::vector<int> value_begin_;  // term t: value_index_[value_begin[t], value_begin[t + 1])
  std::vector<int> value_index_;
  bool coefficients_vary_ = true;
  bool synced_ = false;
  Eigen::VectorXd lo_, hi_;  // shifted bounds (buffers)
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_USER_CONSTRAINT_H_
