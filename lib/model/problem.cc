#include "model/problem.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "model/term_checks.h"

namespace steplab::model {

const char* ToString(ProblemType type) {
  switch (type) {
    case ProblemType::kLP: return "LP";
    case ProblemType::kQP: return "QP";
    case ProblemType::kNLP: return "NLP";
  }
  return "?";
}

namespace {
// Structure versions are drawn from one process-wide counter, so two problems
// never share one: (problem address, version) identifies a structure even
// when a problem is destroyed and another is created at the same address.
std::uint64_t NextStructureVersion() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}
}  // namespace

// Everything the NLP view precomputes when the structure changes.
struct Problem::NlpLayout {
  std::uint64_t version = ~std::uint64_t{0};
  // Jacobian: unique (row, col) entries and, per source entry, its slot.
  std::vector<int> jac_rows, jac_cols;
  std::vector<int> jac_linear_slot;              // per linear nonzero, in term order
  std::vector<std::vector<int>> jac_nl_slot;     // per nonlinear constraint entry
  std::vector<std::vector<double>> jac_nl_values;
  // Hessian (lower triangle): unique entries and slots of each source.
  std::vector<int> hess_rows, hess_cols;
  std::vector<int> hess_quad_slot;               // per quadratic-cost nonzero
  std::vector<std::vector<int>> hess_cost_slot, hess_con_slot;
  std::vector<std::vector<double>> hess_cost_values, hess_con_values;
  // Local-to-global column maps and gather buffers.
  std::vector<std::vector<int>> linear_cols, quad_cols, nlc_cols, nlf_cols;
  std::vector<Eigen::VectorXd> nlc_x, nlf_x, nlc_lambda, nlf_grad;
  std::vector<int> nlc_row_offset;
};

Problem::Problem() : nlp_(std::make_unique<NlpLayout>()) {}
Problem::~Problem() = default;

// ---- variables -------------------------------------------------------------

BlockId Problem::AddVariables(const std::string& name, int size) {
  const int n = std::max(size, 0);  // a bad size is reported by the overload below
  return AddVariables(name, size, Eigen::VectorXd::Constant(n, -kInfinity),
                      Eigen::VectorXd::Constant(n, kInfinity), Eigen::VectorXd::Zero(n));
}

BlockId Problem::AddVariables(const std::string& name, int size, const Eigen::VectorXd& lower,
                              const Eigen::VectorXd& upper, const Eigen::VectorXd& initial) {
  if (name.empty()) throw std::invalid_argument("AddVariables: empty block name");
  if (size <= 0)
    throw std::invalid_argument("AddVariables('" + name + "'): size " + std::to_string(size) +
                                ", expected ≥ 1");
  for (const auto& b : blocks_)
    if (b.name == name) throw std::invalid_argument("AddVariables: duplicate block '" + name + "'");
  const std::string what = "variable block '" + name + "'";
  internal::CheckBounds(lower, upper, size, {"variable block", name});
  if (initial.size() != size)
    throw std::invalid_argument(what + ": initial values have size " +
                                std::to_string(initial.size()) + ", expected " +
                                std::to_string(size));
  internal::CheckFiniteVector(initial, {"variable block", name}, "initial");
  VariableBlock b{name, num_variables_, size, lower, upper, initial};
  blocks_.push_back(std::move(b));
  num_variables_ += size;
  structure_version_ = NextStructureVersion();
  return static_cast<BlockId>(blocks_.size() - 1);
}

const VariableBlock& Problem::block(BlockId id) const {
  if (id < 0 || id >= num_blocks())
    throw std::invalid_argument("unknown block id " + std::to_string(id));
  return blocks_[id];
}

BlockId Problem::block_id(const std::string& name) const {
  for (int i = 0; i < num_blocks(); ++i)
    if (blocks_[i].name == name) return i;
  throw std::invalid_argument("unknown variable block '" + name + "'");
}

void Problem::SetVariableBounds(BlockId id, const Eigen::Ref<const Eigen::VectorXd>& lower,
                                const Eigen::Ref<const Eigen::VectorXd>& upper) {
  block(id);  // validates id
  VariableBlock& b = blocks_[id];
  internal::CheckBounds(lower, upper, b.size, {"variable block", b.name});
  b.lower = lower;
  b.upper = upper;
  qp_variable_bounds_changed_ = true;
}

void Problem::SetInitialValues(BlockId id, const Eigen::Ref<const Eigen::VectorXd>& initial) {
  block(id);  // validates id
  VariableBlock& b = blocks_[id];
  if (initial.size() != b.size)
    throw std::invalid_argument("variable block '" + b.name + "': initial values have size " +
                                std::to_string(initial.size()) + ", expected " +
                                std::to_string(b.size));
  internal::CheckFiniteVector(initial, {"variable block", b.name}, "initial");
  b.initial = initial;
}

// ---- terms -----------------------------------------------------------------

void Problem::CheckBlocks(const std::vector<BlockId>& blocks, std::vector<int>* block_columns,
                          int* local_size) const {
  if (blocks.empty()) throw std::invalid_argument("a term must touch at least one block");
  block_columns->clear();
  *local_size = 0;
  for (size_t k = 0; k < blocks.size(); ++k) {
    const VariableBlock& b = block(blocks[k]);
    for (size_t j = 0; j < k; ++j)
      if (blocks[j] == blocks[k])
        throw std::invalid_argument("block '" + b.name + "' listed twice in one term");
    block_columns->push_back(*local_size);
    *local_size += b.size;
  }
}

LinearConstraint& Problem::AddLinearConstraint(const std::string& name,
                                               const std::vector<BlockId>& blocks,
                                               const SparseMatrix& A,
                                               const Eigen::VectorXd& lower,
                                               const Eigen::VectorXd& upper) {
  for (const auto& c : linear_)
    if (c->name() == name)
      throw std::invalid_argument("duplicate linear constraint '" + name + "'");
  std::vector<int> cols;
  int local = 0;
  CheckBlocks(blocks, &cols, &local);
  if (A.cols() != local || A.rows() <= 0)
    throw std::invalid_argument("linear constraint '" + name + "': A is " +
                                std::to_string(A.rows()) + "x" + std::to_string(A.cols()) +
                                ", expected ≥1 rows and " + std::to_string(local) +
                                " columns (the touched blocks' sizes)");
  linear_.push_back(std::make_unique<LinearConstraint>(name, blocks, cols, A, lower, upper));
  structure_version_ = NextStructureVersion();
  return *linear_.back();
}

QuadraticCost& Problem::AddQuadraticCost(const std::string& name,
                                         const std::vector<BlockId>& blocks,
                                         const SparseMatrix& P_upper, const Eigen::VectorXd& q,
                                         double c) {
  for (const auto& t : costs_)
    if (t->name() == name) throw std::invalid_argument("duplicate quadratic cost '" + name + "'");
  std::vector<int> cols;
  int local = 0;
  CheckBlocks(blocks, &cols, &local);
  if (P_upper.cols() != local || q.size() != local)
    throw std::invalid_argument("quadratic cost '" + name + "': P has " +
                                std::to_string(P_upper.cols()) + " columns and q " +
                                std::to_string(q.size()) + " entries, expected " +
                                std::to_string(local) + " (the touched blocks' sizes)");
  costs_.push_back(std::make_unique<QuadraticCost>(name, blocks, cols, P_upper, q, c));
  structure_version_ = NextStructureVersion();
  return *costs_.back();
}

namespace {
// A declared Hessian pattern lies in the local space and in the upper
// triangle (row ≤ col), so that no entry is counted twice.
void CheckHessianPattern(const std::vector<SparsityEntry>& pattern, int local,
                         const std::string& what) {
  for (const auto& [r, c] : pattern)
    if (r < 0 || c < 0 || r >= local || c >= local || r > c)
      throw std::invalid_argument(what + ": Hessian pattern entry (" + std::to_string(r) + "," +
                                  std::to_string(c) + ") is out of range or below the diagonal, "
                                  "expected 0 ≤ row ≤ col < " + std::to_string(local));
}
}  // namespace

void Problem::AddNonlinearConstraint(std::shared_ptr<NonlinearConstraint> term) {
  if (!term) throw std::invalid_argument("AddNonlinearConstraint: null term");
  std::vector<int> cols;
  int local = 0;
  CheckBlocks(term->blocks(), &cols, &local);
  internal::CheckBounds(term->lower, term->upper, term->rows(),
                        {"nonlinear constraint", term->name()});
  for (const auto& [r, c] : term->JacobianPattern())
    if (r < 0 || r >= term->rows() || c < 0 || c >= local)
      throw std::invalid_argument("nonlinear constraint '" + term->name() +
                                  "': Jacobian pattern entry (" + std::to_string(r) + "," +
                                  std::to_string(c) + ") out of range");
  if (term->HasHessian())
    CheckHessianPattern(term->HessianPattern(), local,
                        "nonlinear constraint '" + term->name() + "'");
  nl_constraints_.push_back(std::move(term));
  structure_version_ = NextStructureVersion();
}

void Problem::AddNonlinearCost(std::shared_ptr<NonlinearCost> term) {
  if (!term) throw std::invalid_argument("AddNonlinearCost: null term");
  std::vector<int> cols;
  int local = 0;
  CheckBlocks(term->blocks(), &cols, &local);
  if (term->HasHessian())
    CheckHessianPattern(term->HessianPattern(), local, "nonlinear cost '" + term->name() + "'");
  nl_costs_.push_back(std::move(term));
  structure_version_ = NextStructureVersion();
}

namespace {
template <typename Term>
void RefuseSealed(const Term& term, const char* kind) {
  if (term.owner().empty()) return;
  throw std::logic_error(std::string(kind) + " '" + term.name() + "' belongs to " +
                         term.owner() +
                         ", which writes its values every tick: it cannot be written through "
                         "Problem (read it through a const Problem&; add your own term and "
                         "keep the reference AddLinearConstraint/AddQuadraticCost returns)");
}
}  // namespace

const LinearConstraint& Problem::linear_constraint(const std::string& name) const {
  for (const auto& c : linear_)
    if (c->name() == name) return *c;
  throw std::invalid_argument("unknown linear constraint '" + name + "'");
}

const QuadraticCost& Problem::quadratic_cost(const std::string& name) const {
  for (const auto& c : costs_)
    if (c->name() == name) return *c;
  throw std::invalid_argument("unknown quadratic cost '" + name + "'");
}

LinearConstraint& Problem::linear_constraint(const std::string& name) {
  const LinearConstraint& c = static_cast<const Problem&>(*this).linear_constraint(name);
  RefuseSealed(c, "linear constraint");
  return const_cast<LinearConstraint&>(c);
}

QuadraticCost& Problem::quadratic_cost(const std::string& name) {
  const QuadraticCost& c = static_cast<const Problem&>(*this).quadratic_cost(name);
  RefuseSealed(c, "quadratic cost");
  return const_cast<QuadraticCost&>(c);
}

void Problem::SealTerm(const LinearConstraint& term, const std::string& owner) {
  if (owner.empty()) throw std::invalid_argument("SealTerm: empty owner");
  for (auto& c : linear_) {
    if (c.get() != &term) continue;
    if (!c->owner_.empty())
      throw std::logic_error("SealTerm: linear constraint '" + c->name() + "' belongs to " +
                             c->owner_ + " already");
    c->owner_ = owner;
    return;
  }
  throw std::invalid_argument("SealTerm: linear constraint '" + term.name() +
                              "' is not a term of this problem");
}

void Problem::SealTerms(const std::string& owner) {
  if (owner.empty()) throw std::invalid_argument("SealTerms: empty owner");
  for (auto& c : linear_)
    if (c->owner_.empty()) c->owner_ = owner;
  for (auto& c : costs_)
    if (c->owner_.empty()) c->owner_ = owner;
}

int Problem::linear_row_offset(const std::string& name) const {
  int row = 0;
  for (const auto& c : linear_) {
    if (c->name() == name) return row;
    row += c->rows();
  }
  throw std::invalid_argument("unknown linear constraint '" + name + "'");
}

int Problem::num_linear_rows() const {
  int rows = 0;
  for (const auto& c : linear_) rows += c->rows();
  return rows;
}

int Problem::num_nonlinear_rows() const {
  int rows = 0;
  for (const auto& c : nl_constraints_) rows += c->rows();
  return rows;
}

ProblemType Problem::type() const {
  if (!nl_constraints_.empty() || !nl_costs_.empty()) return ProblemType::kNLP;
  for (const auto& c : costs_)
    if (c->P().nonZeros() > 0) return ProblemType::kQP;
  return ProblemType::kLP;
}

// ---- helpers ----------------------------------------------------------------

namespace {

// local column -> global column for a term touching `blocks`.
std::vector<int> LocalToGlobal(const std::vector<VariableBlock>& all,
                               const std::vector<BlockId>& blocks) {
  std::vector<int> map;
  for (BlockId b : blocks)
    for (int i = 0; i < all[b].size; ++i) map.push_back(all[b].offset + i);
  return map;
}

struct Entry {
  int row, col, source;
};

// Sorts entries column-major and merges duplicates; writes the unique
// entries' rows/cols and, per source index, its slot.
void Uniquify(std::vector<Entry> entries, int num_sources, std::vector<int>* rows,
              std::vector<int>* cols, std::vector<int>* slot_of_source) {
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.col != b.col ? a.col < b.col : a.row < b.row;
  });
  rows->clear();
  cols->clear();
  slot_of_source->assign(num_sources, -1);
  for (const Entry& e : entries) {
    if (rows->empty() || rows->back() != e.row || cols->back() != e.col) {
      rows->push_back(e.row);
      cols->push_back(e.col);
    }
    if (e.source >= 0) (*slot_of_source)[e.source] = static_cast<int>(rows->size()) - 1;
  }
}

// Adds term nonzero k, going to lowered nonzero `slot`, to the last run if
// it continues it, else as a new run.
template <typename Run>
void AppendToRuns(int k, int slot, std::vector<Run>* runs) {
  if (!runs->empty()) {
    Run& last = runs->back();
    if (last.k + last.length == k && last.slot + last.length == slot) {
      ++last.length;
      return;
    }
  }
  runs->push_back({k, slot, 1});
}

// Builds a CSC matrix (values zero) from unique, column-sorted entries.
SparseMatrix CscFromEntries(int rows, int cols, const std::vector<int>& r,
                            const std::vector<int>& c) {
  SparseMatrix M(rows, cols);
  M.resizeNonZeros(static_cast<Eigen::Index>(r.size()));
  std::fill(M.outerIndexPtr(), M.outerIndexPtr() + cols + 1, 0);
  for (size_t k = 0; k < r.size(); ++k) {
    M.innerIndexPtr()[k] = r[k];
    M.valuePtr()[k] = 0.0;
    ++M.outerIndexPtr()[c[k] + 1];
  }
  for (int j = 0; j < cols; ++j) M.outerIndexPtr()[j + 1] += M.outerIndexPtr()[j];
  return M;
}

}  // namespace

// ---- the QP view --------------------------------------------------------------

void Problem::BuildQpStructure() {
  const int n = num_variables_;
  const int L = num_linear_rows();
  std::vector<Entry> a_entries;
  int src = 0, row0 = 0;
  for (const auto& c : linear_) {
    const auto l2g = LocalToGlobal(blocks_, c->blocks());
    const SparseMatrix& A = c->A();
    for (int j = 0; j < A.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(A, j); it; ++it)
        a_entries.push_back({row0 + static_cast<int>(it.row()), l2g[j], src++});
    row0 += c->rows();
  }
  const int a_sources = src;
  for (int i = 0; i < n; ++i) a_entries.push_back({L + i, i, -1});
  std::vector<int> rows, cols;
  Uniquify(std::move(a_entries), a_sources, &rows, &cols, &qp_A_map_);
  qp_A_runs_.clear();
  qp_A_runs_begin_.assign(1, 0);
  src = 0;
  for (const auto& c : linear_) {
    for (int k = 0; k < c->A().nonZeros(); ++k) AppendToRuns(k, qp_A_map_[src++], &qp_A_runs_);
    qp_A_runs_begin_.push_back(static_cast<int>(qp_A_runs_.size()));
  }
  qp_.A = CscFromEntries(L + n, n, rows, cols);
  // Identity rows: value 1, never changes.
  for (int j = 0; j < n; ++j)
    for (int k = qp_.A.outerIndexPtr()[j]; k < qp_.A.outerIndexPtr()[j + 1]; ++k)
      if (qp_.A.innerIndexPtr()[k] == L + j) qp_.A.valuePtr()[k] = 1.0;

  std::vector<Entry> p_entries;
  src = 0;
  for (const auto& c : costs_) {
    const auto l2g = LocalToGlobal(blocks_, c->blocks());
    const SparseMatrix& P = c->P();
    for (int j = 0; j < P.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
        const int gi = l2g[it.row()], gj = l2g[j];
        p_entries.push_back({std::min(gi, gj), std::max(gi, gj), src++});
      }
  }
  std::vector<int> p_map;
  Uniquify(std::move(p_entries), src, &rows, &cols, &p_map);
  qp_.P = CscFromEntries(n, n, rows, cols);
  // Split each cost's nonzeros into those with a lowered entry of their own
  // (refreshed by a copy) and those summed with other costs' (re-summed).
  std::vector<int> sources_of_slot(rows.size(), 0);
  for (int slot : p_map) ++sources_of_slot[slot];
  std::vector<int> shared_index(rows.size(), -1);
  qp_P_shared_slot_.clear();
  for (size_t slot = 0; slot < rows.size(); ++slot)
    if (sources_of_slot[slot] > 1) {
      shared_index[slot] = static_cast<int>(qp_P_shared_slot_.size());
      qp_P_shared_slot_.push_back(static_cast<int>(slot));
    }
  qp_P_shared_begin_.assign(qp_P_shared_slot_.size() + 1, 0);
  for (int slot : p_map)
    if (shared_index[slot] >= 0) ++qp_P_shared_begin_[shared_index[slot] + 1];
  for (size_t s = 0; s < qp_P_shared_slot_.size(); ++s)
    qp_P_shared_begin_[s + 1] += qp_P_shared_begin_[s];
  qp_P_shared_cost_.assign(qp_P_shared_begin_.back(), 0);
  qp_P_shared_k_.assign(qp_P_shared_begin_.back(), 0);
  std::vector<int> fill(qp_P_shared_begin_.begin(), qp_P_shared_begin_.end() - 1);
  qp_P_costs_.assign(costs_.size(), CostLowering{});
  src = 0;
  for (size_t i = 0; i < costs_.size(); ++i) {  // sources in cost order: the sum order
    CostLowering& lowering = qp_P_costs_[i];
    for (int k = 0; k < costs_[i]->P().nonZeros(); ++k) {
      const int slot = p_map[src++];
      if (shared_index[slot] < 0) {
        AppendToRuns(k, slot, &lowering.own);
      } else {
        const int at = fill[shared_index[slot]]++;
        qp_P_shared_cost_[at] = static_cast<int>(i);
        qp_P_shared_k_[at] = k;
        lowering.shares = true;
      }
    }
  }
  qp_.q.setZero(n);
  qp_.l.setZero(L + n);
  qp_.u.setZero(L + n);
  qp_version_ = structure_version_;
}

// Copies what the terms marked changed (everything when `all`) and clears
// the marks. Every lowered value is computed as a full lowering computes it:
// a P entry of one cost as 0 + v (so −0 becomes +0, as a zero-filled sum
// would give), a shared one as ((0 + v_1) + v_2) + … in cost order, q and r
// as the sums over all costs in cost order.
void Problem::RefreshQpValues(bool all) {
  const int n = num_variables_;
  const int L = static_cast<int>(qp_.l.size()) - n;
  int src = 0, row0 = 0;
  double* av = qp_.A.valuePtr();
  for (size_t i = 0; i < linear_.size(); ++i) {
    LinearConstraint& t = *linear_[i];
    const double* v = t.A_.valuePtr();
    const int nnz = static_cast<int>(t.A_.nonZeros());
    const int* map = qp_A_map_.data() + src;
    if (all || t.values_changed_all_) {
      for (int r = qp_A_runs_begin_[i]; r < qp_A_runs_begin_[i + 1]; ++r) {
        const Run& run = qp_A_runs_[r];
        std::copy(v + run.k, v + run.k + run.length, av + run.slot);
      }
    } else if (t.values_changed_some_) {
      for (size_t w = 0; w < t.changed_chunks_.size(); ++w) {
        for (std::uint64_t bits = t.changed_chunks_[w]; bits != 0; bits &= bits - 1) {
          const int chunk = static_cast<int>(w) * 64 + __builtin_ctzll(bits);
          const int end = std::min(nnz, (chunk + 1) * LinearConstraint::kChunk);
          for (int k = chunk * LinearConstraint::kChunk; k < end; ++k) av[map[k]] = v[k];
        }
      }
    }
    if (t.values_changed_some_) std::fill(t.changed_chunks_.begin(), t.changed_chunks_.end(), 0);
    t.values_changed_all_ = t.values_changed_some_ = false;
    if (all || t.bounds_changed_) {
      qp_.l.segment(row0, t.rows()) = t.lower_;
      qp_.u.segment(row0, t.rows()) = t.upper_;
      t.bounds_changed_ = false;
    }
    src += nnz;
    row0 += t.rows();
  }
  if (all || qp_variable_bounds_changed_) {
    for (const auto& b : blocks_) {
      qp_.l.segment(L + b.offset, b.size) = b.lower;
      qp_.u.segment(L + b.offset, b.size) = b.upper;
    }
    qp_variable_bounds_changed_ = false;
  }

  double* pv = qp_.P.valuePtr();
  bool shared_changed = false, linear_changed = all;
  for (size_t i = 0; i < costs_.size(); ++i) {
    const QuadraticCost& c = *costs_[i];
    linear_changed = linear_changed || c.linear_changed_;
    if (!all && !c.hessian_changed_) continue;
    const CostLowering& lowering = qp_P_costs_[i];
    const double* v = c.P_.valuePtr();
    for (const Run& run : lowering.own) {
      const double* from = v + run.k;
      double* to = pv + run.slot;
      for (int e = 0; e < run.length; ++e) to[e] = 0.0 + from[e];
    }
    shared_changed = shared_changed || lowering.shares;
  }
  if (shared_changed) {
    for (size_t s = 0; s < qp_P_shared_slot_.size(); ++s) {
      const int begin = qp_P_shared_begin_[s], end = qp_P_shared_begin_[s + 1];
      bool changed = all;
      for (int e = begin; e < end && !changed; ++e)
        changed = costs_[qp_P_shared_cost_[e]]->hessian_changed_;
      if (!changed) continue;
      double sum = 0.0;
      for (int e = begin; e < end; ++e)
        sum += costs_[qp_P_shared_cost_[e]]->P_.valuePtr()[qp_P_shared_k_[e]];
      pv[qp_P_shared_slot_[s]] = sum;
    }
  }
  if (linear_changed) {
    qp_.q.setZero();
    qp_.r = 0.0;
    for (const auto& c : costs_) {
      int local = 0;
      for (BlockId b : c->blocks()) {
        qp_.q.segment(blocks_[b].offset, blocks_[b].size) +=
            c->q().segment(local, blocks_[b].size);
        local += blocks_[b].size;
      }
      qp_.r += c->c();
    }
  }
  for (const auto& c : costs_) c->hessian_changed_ = c->linear_changed_ = false;
}

const QpData& Problem::LowerToQp() {
  if (type() == ProblemType::kNLP)
    throw std::logic_error("LowerToQp: the problem has nonlinear terms (it is an NLP)");
  if (num_variables_ == 0) throw std::logic_error("LowerToQp: the problem has no variables");
  const bool rebuilt = qp_version_ != structure_version_;
  if (rebuilt) BuildQpStructure();
  RefreshQpValues(rebuilt);
  return qp_;
}

// ---- the NLP view -------------------------------------------------------------

void Problem::BuildNlpLayout() {
  NlpLayout& L = *nlp_;
  L.linear_cols.clear();
  L.quad_cols.clear();
  L.nlc_cols.clear();
  L.nlf_cols.clear();
  for (const auto& c : linear_) L.linear_cols.push_back(LocalToGlobal(blocks_, c->blocks()));
  for (const auto& c : costs_) L.quad_cols.push_back(LocalToGlobal(blocks_, c->blocks()));
  for (const auto& c : nl_constraints_) L.nlc_cols.push_back(LocalToGlobal(blocks_, c->blocks()));
  for (const auto& c : nl_costs_) L.nlf_cols.push_back(LocalToGlobal(blocks_, c->blocks()));

  // Jacobian.
  std::vector<Entry> entries;
  int src = 0, row0 = 0;
  for (size_t t = 0; t < linear_.size(); ++t) {
    const SparseMatrix& A = linear_[t]->A();
    for (int j = 0; j < A.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(A, j); it; ++it)
        entries.push_back({row0 + static_cast<int>(it.row()), L.linear_cols[t][j], src++});
    row0 += linear_[t]->rows();
  }
  const int linear_sources = src;
  std::vector<std::vector<SparsityEntry>> nl_patterns;
  L.nlc_row_offset.clear();
  for (size_t t = 0; t < nl_constraints_.size(); ++t) {
    L.nlc_row_offset.push_back(row0);
    nl_patterns.push_back(nl_constraints_[t]->JacobianPattern());
    for (const auto& [r, c] : nl_patterns.back())
      entries.push_back({row0 + r, L.nlc_cols[t][c], src++});
    row0 += nl_constraints_[t]->rows();
  }
  std::vector<int> slots;
  Uniquify(std::move(entries), src, &L.jac_rows, &L.jac_cols, &slots);
  L.jac_linear_slot.assign(slots.begin(), slots.begin() + linear_sources);
  L.jac_nl_slot.clear();
  L.jac_nl_values.clear();
  int offset = linear_sources;
  for (const auto& p : nl_patterns) {
    L.jac_nl_slot.emplace_back(slots.begin() + offset, slots.begin() + offset + p.size());
    L.jac_nl_values.emplace_back(p.size());
    offset += static_cast<int>(p.size());
  }

  // Hessian, lower triangle (row ≥ col).
  entries.clear();
  src = 0;
  for (size_t t = 0; t < costs_.size(); ++t) {
    const SparseMatrix& P = costs_[t]->P();
    for (int j = 0; j < P.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
        const int gi = L.quad_cols[t][it.row()], gj = L.quad_cols[t][j];
        entries.push_back({std::max(gi, gj), std::min(gi, gj), src++});
      }
  }
  const int quad_sources = src;
  std::vector<int> cost_sizes, con_sizes;
  for (size_t t = 0; t < nl_costs_.size(); ++t) {
    const auto p = nl_costs_[t]->HasHessian() ? nl_costs_[t]->HessianPattern()
                                              : std::vector<SparsityEntry>{};
    cost_sizes.push_back(static_cast<int>(p.size()));
    for (const auto& [r, c] : p) {
      const int gi = L.nlf_cols[t][r], gj = L.nlf_cols[t][c];
      entries.push_back({std::max(gi, gj), std::min(gi, gj), src++});
    }
  }
  for (size_t t = 0; t < nl_constraints_.size(); ++t) {
    const auto p = nl_constraints_[t]->HasHessian() ? nl_constraints_[t]->HessianPattern()
                                                    : std::vector<SparsityEntry>{};
    con_sizes.push_back(static_cast<int>(p.size()));
    for (const auto& [r, c] : p) {
      const int gi = L.nlc_cols[t][r], gj = L.nlc_cols[t][c];
      entries.push_back({std::max(gi, gj), std::min(gi, gj), src++});
    }
  }
  Uniquify(std::move(entries), src, &L.hess_rows, &L.hess_cols, &slots);
  L.hess_quad_slot.assign(slots.begin(), slots.begin() + quad_sources);
  offset = quad_sources;
  L.hess_cost_slot.clear();
  L.hess_cost_values.clear();
  for (int s : cost_sizes) {
    L.hess_cost_slot.emplace_back(slots.begin() + offset, slots.begin() + offset + s);
    L.hess_cost_values.emplace_back(s);
    offset += s;
  }
  L.hess_con_slot.clear();
  L.hess_con_values.clear();
  for (int s : con_sizes) {
    L.hess_con_slot.emplace_back(slots.begin() + offset, slots.begin() + offset + s);
    L.hess_con_values.emplace_back(s);
    offset += s;
  }

  // Gather buffers.
  L.nlc_x.clear();
  L.nlc_lambda.clear();
  for (size_t t = 0; t < nl_constraints_.size(); ++t) {
    L.nlc_x.emplace_back(static_cast<int>(L.nlc_cols[t].size()));
    L.nlc_lambda.emplace_back(nl_constraints_[t]->rows());
  }
  L.nlf_x.clear();
  L.nlf_grad.clear();
  for (size_t t = 0; t < nl_costs_.size(); ++t) {
    L.nlf_x.emplace_back(static_cast<int>(L.nlf_cols[t].size()));
    L.nlf_grad.emplace_back(static_cast<int>(L.nlf_cols[t].size()));
  }
  L.version = structure_version_;
}

void Problem::NlpVariableBounds(double* lower, double* upper) const {
  for (const auto& b : blocks_)
    for (int i = 0; i < b.size; ++i) {
      lower[b.offset + i] = b.lower[i];
      upper[b.offset + i] = b.upper[i];
    }
}

void Problem::NlpRowBounds(double* lower, double* upper) const {
  int row = 0;
  for (const auto& c : linear_)
    for (int i = 0; i < c->rows(); ++i, ++row) {
      lower[row] = c->lower()[i];
      upper[row] = c->upper()[i];
    }
  for (const auto& c : nl_constraints_) {
    // lower/upper are public members: check they still have the declared size.
    if (c->lower.size() != c->rows() || c->upper.size() != c->rows())
      throw std::invalid_argument("nonlinear constraint '" + c->name() + "': bounds have sizes " +
                                  std::to_string(c->lower.size()) + " and " +
                                  std::to_string(c->upper.size()) + ", expected " +
                                  std::to_string(c->rows()));
    for (int i = 0; i < c->rows(); ++i, ++row) {
      lower[row] = c->lower[i];
      upper[row] = c->upper[i];
    }
  }
}

void Problem::NlpInitialPoint(double* x) const {
  for (const auto& b : blocks_)
    for (int i = 0; i < b.size; ++i) x[b.offset + i] = b.initial[i];
}

double Problem::NlpObjective(const double* x) {
  if (nlp_->version != structure_version_) BuildNlpLayout();
  NlpLayout& L = *nlp_;
  double f = 0.0;
  for (size_t t = 0; t < costs_.size(); ++t) {
    const auto& c = *costs_[t];
    const auto& cols = L.quad_cols[t];
    const SparseMatrix& P = c.P();
    for (int j = 0; j < P.outerSize(); ++j) {
      const double xj = x[cols[j]];
      for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
        const double v = it.value() * x[cols[it.row()]] * xj;
        f += (it.row() == j) ? 0.5 * v : v;
      }
      f += c.q()[j] * xj;
    }
    f += c.c();
  }
  for (size_t t = 0; t < nl_costs_.size(); ++t) {
    Eigen::VectorXd& xl = L.nlf_x[t];
    for (int k = 0; k < xl.size(); ++k) xl[k] = x[L.nlf_cols[t][k]];
    f += nl_costs_[t]->Evaluate(xl);
  }
  return f;
}

void Problem::NlpGradient(const double* x, double* gradient) {
  if (nlp_->version != structure_version_) BuildNlpLayout();
  NlpLayout& L = *nlp_;
  std::fill(gradient, gradient + num_variables_, 0.0);
  for (size_t t = 0; t < costs_.size(); ++t) {
    const auto& c = *costs_[t];
    const auto& cols = L.quad_cols[t];
    const SparseMatrix& P = c.P();
    for (int j = 0; j < P.outerSize(); ++j) {
      for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
        const int i = static_cast<int>(it.row());
        gradient[cols[i]] += it.value() * x[cols[j]];
        if (i != j) gradient[cols[j]] += it.value() * x[cols[i]];
      }
      gradient[cols[j]] += c.q()[j];
    }
  }
  for (size_t t = 0; t < nl_costs_.size(); ++t) {
    Eigen::VectorXd& xl = L.nlf_x[t];
    for (int k = 0; k < xl.size(); ++k) xl[k] = x[L.nlf_cols[t][k]];
    nl_costs_[t]->FillGradient(xl, L.nlf_grad[t]);
    for (int k = 0; k < xl.size(); ++k) gradient[L.nlf_cols[t][k]] += L.nlf_grad[t][k];
  }
}

void Problem::NlpConstraints(const double* x, double* g) {
  if (nlp_->version != structure_version_) BuildNlpLayout();
  NlpLayout& L = *nlp_;
  int row0 = 0;
  for (size_t t = 0; t < linear_.size(); ++t) {
    const SparseMatrix& A = linear_[t]->A();
    std::fill(g + row0, g + row0 + A.rows(), 0.0);
    for (int j = 0; j < A.outerSize(); ++j) {
      const double xj = x[L.linear_cols[t][j]];
      for (SparseMatrix::InnerIterator it(A, j); it; ++it) g[row0 + it.row()] += it.value() * xj;
    }
    row0 += static_cast<int>(A.rows());
  }
  for (size_t t = 0; t < nl_constraints_.size(); ++t) {
    Eigen::VectorXd& xl = L.nlc_x[t];
    for (int k = 0; k < xl.size(); ++k) xl[k] = x[L.nlc_cols[t][k]];
    const int rows = nl_constraints_[t]->rows();
    Eigen::Map<Eigen::VectorXd> gm(g + row0, rows);
    nl_constraints_[t]->Evaluate(xl, gm);
    row0 += rows;
  }
}

int Problem::NlpJacobianNonZeros() {
  if (nlp_->version != structure_version_) BuildNlpLayout();
  return static_cast<int>(nlp_->jac_rows.size());
}

void Problem::NlpJacobianStructure(int* rows, int* cols) {
  if (nlp_->version != structure_version_) BuildNlpLayout();
  std::copy(nlp_->jac_rows.begin(), nlp_->jac_rows.end(), rows);
  std::copy(nlp_->jac_cols.begin(), nlp_->jac_cols.end(), cols);
}

void Problem::NlpJacobianValues(const double* x, double* values) {
  if (nlp_->version != structure_version_) BuildNlpLayout();
  NlpLayout& L = *nlp_;
  std::fill(values, values + L.jac_rows.size(), 0.0);
  int src = 0;
  for (const auto& c : linear_) {
    const double* v = c->A().valuePtr();
    for (int k = 0; k < c->A().nonZeros(); ++k) values[L.jac_linear_slot[src++]] += v[k];
  }
  for (size_t t = 0; t < nl_constraints_.size(); ++t) {
    Eigen::VectorXd& xl = L.nlc_x[t];
    for (int k = 0; k < xl.size(); ++k) xl[k] = x[L.nlc_cols[t][k]];
    std::vector<double>& buf = L.jac_nl_values[t];
    nl_constraints_[t]->FillJacobian(xl, buf.data());
    for (size_t k = 0; k < buf.size(); ++k) values[L.jac_nl_slot[t][k]] += buf[k];
  }
}

bool Problem::NlpHasExactHessian() const {
  for (const auto& c : nl_constraints_)
    if (!c->HasHessian()) return false;
  for (const auto& c : nl_costs_)
    if (!c->HasHessian()) return false;
  return true;
}

int Problem::NlpHessianNonZeros() {
  if (nlp_->version != structure_version_) BuildNlpLayout();
  return static_cast<int>(nlp_->hess_rows.size());
}

void Problem::NlpHessianStructure(int* rows, int* cols) {
  if (nlp_->version != structure_version_) BuildNlpLayout();
  std::copy(nlp_->hess_rows.begin(), nlp_->hess_rows.end(), rows);
  std::copy(nlp_->hess_cols.begin(), nlp_->hess_cols.end(), cols);
}

void Problem::NlpHessianValues(const double* x, double obj_factor, const double* lambda,
                               double* values) {
  if (nlp_->version != structure_version_) BuildNlpLayout();
  NlpLayout& L = *nlp_;
  std::fill(values, values + L.hess_rows.size(), 0.0);
  int src = 0;
  for (const auto& c : costs_) {
    const double* v = c->P().valuePtr();
    for (int k = 0; k < c->P().nonZeros(); ++k) values[L.hess_quad_slot[src++]] += obj_factor * v[k];
  }
  for (size_t t = 0; t < nl_costs_.size(); ++t) {
    if (!nl_costs_[t]->HasHessian()) continue;
    Eigen::VectorXd& xl = L.nlf_x[t];
    for (int k = 0; k < xl.size(); ++k) xl[k] = x[L.nlf_cols[t][k]];
    std::vector<double>& buf = L.hess_cost_values[t];
    nl_costs_[t]->FillHessian(xl, buf.data());
    for (size_t k = 0; k < buf.size(); ++k) values[L.hess_cost_slot[t][k]] += obj_factor * buf[k];
  }
  for (size_t t = 0; t < nl_constraints_.size(); ++t) {
    if (!nl_constraints_[t]->HasHessian()) continue;
    Eigen::VectorXd& xl = L.nlc_x[t];
    for (int k = 0; k < xl.size(); ++k) xl[k] = x[L.nlc_cols[t][k]];
    Eigen::VectorXd& lam = L.nlc_lambda[t];
    for (int k = 0; k < lam.size(); ++k) lam[k] = lambda[L.nlc_row_offset[t] + k];
    std::vector<double>& buf = L.hess_con_values[t];
    nl_constraints_[t]->FillHessian(xl, lam, buf.data());
    for (size_t k = 0; k < buf.size(); ++k) values[L.hess_con_slot[t][k]] += buf[k];
  }
}

Eigen::Ref<const Eigen::VectorXd> BlockValue(const Problem& problem, const Solution& solution,
                                             const std::string& name) {
  const VariableBlock& b = problem.block(problem.block_id(name));
  if (solution.x.size() != problem.num_variables())
    throw std::invalid_argument("BlockValue('" + name + "'): the solution has " +
                                std::to_string(solution.x.size()) + " values, the problem " +
                                std::to_string(problem.num_variables()));
  return solution.x.segment(b.offset, b.size);
}

}  // namespace steplab::model
