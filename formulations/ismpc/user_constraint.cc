#include "ismpc/user_constraint.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ismpc/quantities.h"
#include "model/problem.h"

namespace steplab::ismpc {
namespace {

void CheckBound(const Bound& b, int rows, const std::string& what) {
  const bool sized = b.constant.size() == rows && (!b.parameter || b.scale.size() == rows);
  if (!sized) {
    throw std::invalid_argument(what + ": has " + std::to_string(b.constant.size()) +
                                " entries (scale " + std::to_string(b.scale.size()) +
                                "), expected one per row (" + std::to_string(rows) + ")");
  }
  for (int r = 0; r < rows; ++r) {
    if (std::isnan(b.constant[r]) || (b.parameter && !std::isfinite(b.scale[r]))) {
      throw std::invalid_argument(what + ": entry " + std::to_string(r) + " is NaN or infinite");
    }
  }
}

}  // namespace

UserConstraint::UserConstraint(const std::string& name, const std::vector<Row>& rows,
                               Bound lower, Bound upper, const UserConstraintOptions& options,
                               Quantities* quantities, model::Problem* problem)
    : options_(options), lower_(std::move(lower)), upper_(std::move(upper)) {
  const std::string what = "IS-MPC user constraint '" + name + "'";
  const int R = static_cast<int>(rows.size());
  if (R == 0) throw std::invalid_argument(what + ": no rows");
  CheckBound(lower_, R, what + " lower bound");
  CheckBound(upper_, R, what + " upper bound");
  for (int r = 0; r < R; ++r) {
    if (rows[r].terms.empty()) {
      throw std::invalid_argument(what + ": row " + std::to_string(r) + " has no terms");
    }
    for (const QuantityTerm& t : rows[r].terms) {
      if (!std::isfinite(t.coefficient)) {
        throw std::invalid_argument(what + ": row " + std::to_string(r) +
                                    " has a non-finite coefficient");
      }
      if (t.quantity.kind == Quantity::Kind::kZmp && !options.outside_stability_theory) {
        throw std::invalid_argument(
            what + ": row " + std::to_string(r) +
            " bounds the ZMP. A user constraint on the ZMP restricts where it may be without "
            "reaching the feasibility region or the step timing adaptation, which then "
            "promise feasible QPs that are not: give a ZMP margin with IsmpcController::RestrictZmpRegion, or set "
            "UserConstraintOptions::outside_stability_theory to add it anyway");
      }
    }
  }
  // The expressions, and each row's columns (union of its terms').
  row_begin_.push_back(0);
  std::vector<std::vector<int>> row_columns(R);
  for (int r = 0; r < R; ++r) {
    for (const QuantityTerm& t : rows[r].terms) {
      const AffineExpression& e = quantities->Get(t.quantity);
      expressions_.push_back(&e);
      coefficients_.push_back(t.coefficient);
      row_columns[r].insert(row_columns[r].end(), e.columns().begin(), e.columns().end());
    }
    row_begin_.push_back(static_cast<int>(expressions_.size()));
    std::vector<int>& c = row_columns[r];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    if (c.empty()) {
      throw std::invalid_argument(what + ": row " + std::to_string(r) +
                                  " does not depend on the decision variables (sample 0 is the "
                                  "measured state)");
    }
  }
  coefficients_vary_ = quantities->coefficients_vary();
  // The blocks the columns fall in (in block order) and the local columns.
  std::vector<model::BlockId> blocks;
  std::vector<int> local_start;  // per block id: its first local column, −1 if not listed
  local_start.assign(problem->num_blocks(), -1);
  int local = 0;
  for (model::BlockId id = 0; id < problem->num_blocks(); ++id) {
    const model::VariableBlock& b = problem->block(id);
    bool used = false;
    for (int r = 0; r < R && !used; ++r) {
      const std::vector<int>& c = row_columns[r];
      const auto it = std::lower_bound(c.begin(), c.end(), b.offset);
      used = it != c.end() && *it < b.offset + b.size;
    }
    if (!used) continue;
    blocks.push_back(id);
    local_start[id] = local;
    local += b.size;
  }
  auto to_local = [&](int global) {
    for (model::BlockId id : blocks) {
      const model::VariableBlock& b = problem->block(id);
      if (global >= b.offset && global < b.offset + b.size) return local_start[id] + global - b.offset;
    }
    throw std::logic_error("UserConstraint: column outside the listed blocks");
  };
  std::vector<Eigen::Triplet<double, int>> triplets;
  for (int r = 0; r < R; ++r)
    for (const int g : row_columns[r]) triplets.emplace_back(r, to_local(g), 1.0);
  model::SparseMatrix A(R, local);
  A.setFromTriplets(triplets.begin(), triplets.end());
  A.makeCompressed();
  term_ = &problem->AddLinearConstraint(name, blocks, A, Eigen::VectorXd::Constant(R, -model::kInfinity),
                                        Eigen::VectorXd::Constant(R, model::kInfinity));
  problem->SealTerm(*term_, "the IS-MPC user constraint '" + name +
                                "' (its values follow its quantities after every Update)");
  // Where each expression column goes in A's CSC value array.
  const model::SparseMatrix& S = term_->A();
  value_begin_.push_back(0);
  for (int r = 0; r < R; ++r) {
    for (int t = row_begin_[r]; t < row_begin_[r + 1]; ++t) {
      for (const int g : expressions_[t]->columns()) {
        const int col = to_local(g);
        const int* inner = S.innerIndexPtr();
        const int* begin = inner + S.outerIndexPtr()[col];
        const int* end = inner + S.outerIndexPtr()[col + 1];
        const int* it = std::lower_bound(begin, end, r);
        if (it == end || *it != r) throw std::logic_error("UserConstraint: entry missing");
        value_index_.push_back(static_cast<int>(it - inner));
      }
      value_begin_.push_back(static_cast<int>(value_index_.size()));
    }
  }
  std::fill(term_->mutable_values(), term_->mutable_values() + S.nonZeros(), 0.0);
  lo_.resize(R);
  hi_.resize(R);
}

double UserConstraint::RowValue(int r, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (r < 0 || r >= rows()) throw std::out_of_range("UserConstraint::RowValue: row out of range");
  double v = 0.0;
  for (int t = row_begin_[r]; t < row_begin_[r + 1]; ++t)
    v += coefficients_[t] * expressions_[t]->Evaluate(x);
  return v;
}

void UserConstraint::Sync(bool coefficients) {
  const bool write = !synced_ || (coefficients && coefficients_vary_);
  double* values = write ? term_->mutable_values() : nullptr;
  if (write) std::fill(values, values + term_->A().nonZeros(), 0.0);
  for (int r = 0; r < rows(); ++r) {
    double constant = 0.0;
    for (int t = row_begin_[r]; t < row_begin_[r + 1]; ++t) {
      const AffineExpression& e = *expressions_[t];
      const double a = coefficients_[t];
      constant += a * e.constant();
      if (!write) continue;
      const Eigen::VectorXd& c = e.coefficients();
      const int* index = value_index_.data() + value_begin_[t];
      for (int k = 0; k < c.size(); ++k) values[index[k]] += a * c[k];
    }
    const double lo = lower(r), hi = upper(r);
    lo_[r] = model::IsInfiniteBound(lo) ? lo : lo - constant;
    hi_[r] = model::IsInfiniteBound(hi) ? hi : hi - constant;
  }
  term_->SetBounds(lo_, hi_);
  synced_ = true;
}

}  // namespace steplab::ismpc
