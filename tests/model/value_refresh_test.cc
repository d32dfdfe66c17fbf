// LowerToQp's incremental refresh: a problem kept across many value updates
// (every setter and mutable accessor, ranged marks, costs overlapping on a
// block, −0 values) lowers bit for bit to what a freshly built problem with
// the same values lowers to, and to a dense reference computed here as a full
// lowering defines the values; and what a pointer kept across a lowering does.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <tuple>

#include "lowering_fixture.h"
#include "model/problem.h"

namespace steplab::model {
namespace {

using testing::LoweringFixture;
using testing::Sparse;

// A new problem with the same blocks and terms (values included), lowered.
QpData FreshLowering(const Problem& p) {
  Problem fresh;
  for (int b = 0; b < p.num_blocks(); ++b) {
    const VariableBlock& block = p.block(b);
    fresh.AddVariables(block.name, block.size, block.lower, block.upper, block.initial);
  }
  for (int i = 0; i < p.num_linear_constraints(); ++i) {
    const LinearConstraint& c = p.linear_constraint(i);
    fresh.AddLinearConstraint(c.name(), c.blocks(), c.A(), c.lower(), c.upper());
  }
  for (int i = 0; i < p.num_quadratic_costs(); ++i) {
    const QuadraticCost& c = p.quadratic_cost(i);
    fresh.AddQuadraticCost(c.name(), c.blocks(), c.P(), c.q(), c.c());
  }
  return fresh.LowerToQp();
}

// The lowered values as a full lowering defines them, computed here on
// dense matrices, independently of Problem's refresh: P and q the sums over
// the costs in the order added, starting from +0; A and the bounds copies.
struct DenseReference {
  Eigen::MatrixXd P, A;
  Eigen::VectorXd q, l, u;
  double r = 0.0;
};
DenseReference ReferenceLowering(const Problem& p) {
  const int n = p.num_variables(), L = p.num_linear_rows();
  auto local_to_global = [&](const std::vector<BlockId>& blocks) {
    std::vector<int> map;
    for (BlockId b : blocks)
      for (int i = 0; i < p.block(b).size; ++i) map.push_back(p.block(b).offset + i);
    return map;
  };
  DenseReference ref;
  ref.P = Eigen::MatrixXd::Zero(n, n);
  ref.A = Eigen::MatrixXd::Zero(L + n, n);
  ref.q = Eigen::VectorXd::Zero(n);
  ref.l.resize(L + n);
  ref.u.resize(L + n);
  int row0 = 0;
  for (int i = 0; i < p.num_linear_constraints(); ++i) {
    const LinearConstraint& c = p.linear_constraint(i);
    const auto g = local_to_global(c.blocks());
    for (int j = 0; j < c.A().outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(c.A(), j); it; ++it)
        ref.A(row0 + it.row(), g[j]) = it.value();
    ref.l.segment(row0, c.rows()) = c.lower();
    ref.u.segment(row0, c.rows()) = c.upper();
    row0 += c.rows();
  }
  for (int b = 0; b < p.num_blocks(); ++b) {
    const VariableBlock& block = p.block(b);
    ref.A.block(L + block.offset, block.offset, block.size, block.size).setIdentity();
    ref.l.segment(L + block.offset, block.size) = block.lower;
    ref.u.segment(L + block.offset, block.size) = block.upper;
  }
  for (int i = 0; i < p.num_quadratic_costs(); ++i) {
    const QuadraticCost& c = p.quadratic_cost(i);
    const auto g = local_to_global(c.blocks());
    for (int j = 0; j < c.P().outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(c.P(), j); it; ++it)
        ref.P(std::min(g[it.row()], g[j]), std::max(g[it.row()], g[j])) += it.value();
    for (int k = 0; k < c.local_cols(); ++k) ref.q[g[k]] += c.q()[k];
    ref.r += c.c();
  }
  return ref;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

void ExpectMatchesReference(const QpData& qp, const DenseReference& ref) {
  for (const auto& [M, D, what] : {std::tuple{&qp.P, &ref.P, "P"}, {&qp.A, &ref.A, "A"}})
    for (int j = 0; j < M->outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(*M, j); it; ++it)
        EXPECT_TRUE(SameBits(it.value(), (*D)(it.row(), j)))
            << what << "(" << it.row() << ", " << j << ") = " << it.value() << ", expected "
            << (*D)(it.row(), j);
  for (int i = 0; i < qp.n(); ++i) EXPECT_TRUE(SameBits(qp.q[i], ref.q[i])) << "q " << i;
  for (int i = 0; i < qp.m(); ++i) EXPECT_TRUE(SameBits(qp.l[i], ref.l[i])) << "l " << i;
  for (int i = 0; i < qp.m(); ++i) EXPECT_TRUE(SameBits(qp.u[i], ref.u[i])) << "u " << i;
  EXPECT_TRUE(SameBits(qp.r, ref.r)) << "r";
}

bool SameBits(const double* a, const double* b, Eigen::Index n) {
  return std::memcmp(a, b, sizeof(double) * static_cast<size_t>(n)) == 0;
}

void ExpectSameMatrix(const SparseMatrix& a, const SparseMatrix& b, const char* what) {
  ASSERT_EQ(a.nonZeros(), b.nonZeros()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  EXPECT_EQ(0, std::memcmp(a.outerIndexPtr(), b.outerIndexPtr(), sizeof(int) * (a.cols() + 1)))
      << what;
  EXPECT_EQ(0, std::memcmp(a.innerIndexPtr(), b.innerIndexPtr(), sizeof(int) * a.nonZeros()))
      << what;
  EXPECT_TRUE(SameBits(a.valuePtr(), b.valuePtr(), a.nonZeros())) << what;
}

void ExpectBitIdentical(const QpData& kept, const QpData& fresh) {
  ExpectSameMatrix(kept.P, fresh.P, "P");
  ExpectSameMatrix(kept.A, fresh.A, "A");
  ASSERT_EQ(kept.n(), fresh.n());
  ASSERT_EQ(kept.m(), fresh.m());
  EXPECT_TRUE(SameBits(kept.q.data(), fresh.q.data(), kept.n())) << "q";
  EXPECT_TRUE(SameBits(&kept.r, &fresh.r, 1)) << "r";
  EXPECT_TRUE(SameBits(kept.l.data(), fresh.l.data(), kept.m())) << "l";
  EXPECT_TRUE(SameBits(kept.u.data(), fresh.u.data(), kept.m())) << "u";
}

// Blocks x (6), y (3), z (40); a long constraint (to span several change
// chunks), two short ones; three costs, two overlapping on x and y.
struct RandomProblem {
  Problem p;
  BlockId x, y, z;
  std::mt19937 rng{7};

  Eigen::MatrixXd RandomDense(int rows, int cols, double density) {
    std::uniform_real_distribution<double> value(-2, 2), coin(0, 1);
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j)
        if (coin(rng) < density) m(i, j) = value(rng);
    return m;
  }
  Eigen::MatrixXd RandomUpper(int n) {
    Eigen::MatrixXd m = RandomDense(n, n, 0.6);
    m = m.triangularView<Eigen::Upper>();
    m.diagonal().array() += 3;  // every diagonal entry stored
    return m;
  }
  RandomProblem() {
    x = p.AddVariables("x", 6);
    y = p.AddVariables("y", 3);
    z = p.AddVariables("z", 40, Eigen::VectorXd::Constant(40, -1), Eigen::VectorXd::Ones(40),
                       Eigen::VectorXd::Zero(40));
    p.AddLinearConstraint("long", {z, x}, Sparse(RandomDense(30, 46, 0.5)),
                          Eigen::VectorXd::Constant(30, -1), Eigen::VectorXd::Ones(30));
    p.AddLinearConstraint("short", {y}, Sparse(RandomDense(2, 3, 1.0)), Eigen::Vector2d(-1, 0),
                          Eigen::Vector2d(1, 0));
    p.AddLinearConstraint("pair", {x, y}, Sparse(RandomDense(3, 9, 0.7)),
                          Eigen::Vector3d::Constant(-kInfinity), Eigen::Vector3d::Ones());
    p.AddQuadraticCost("xy", {y, x}, Sparse(RandomUpper(9)), Eigen::VectorXd::Ones(9), 0.5);
    p.AddQuadraticCost("x", {x}, Sparse(RandomUpper(6)), Eigen::VectorXd::Zero(6), 0.25);
    p.AddQuadraticCost("z", {z}, Sparse(RandomUpper(40)), Eigen::VectorXd::Zero(40));
  }
};

TEST(ValueRefresh, KeptProblemEqualsAFreshOneBitForBitAcrossRandomUpdates) {
  RandomProblem r;
  Problem& p = r.p;
  std::uniform_int_distribution<int> op(0, 13);
  std::uniform_real_distribution<double> value(-3, 3), coin(0, 1);
  auto random_value = [&] {  // exact zeros of both signs, to check the +0 rule
    const double c = coin(r.rng);
    return c < 0.1 ? -0.0 : (c < 0.2 ? 0.0 : value(r.rng));
  };
  ExpectBitIdentical(p.LowerToQp(), FreshLowering(p));
  for (int step = 0; step < 400; ++step) {
    const int changes = 1 + step % 3;
    for (int c = 0; c < changes; ++c) {
      const int ci = std::uniform_int_distribution<int>(0, p.num_linear_constraints() - 1)(r.rng);
      const int qi = std::uniform_int_distribution<int>(0, p.num_quadratic_costs() - 1)(r.rng);
      LinearConstraint& con = p.linear_constraint(p.linear_constraint(ci).name());
      QuadraticCost& cost = p.quadratic_cost(p.quadratic_cost(qi).name());
      const int a_nnz = static_cast<int>(con.A().nonZeros());
      const int p_nnz = static_cast<int>(cost.P().nonZeros());
      std::uniform_int_distribution<int> a_entry(0, a_nnz - 1), p_entry(0, p_nnz - 1);
      switch (op(r.rng)) {
        case 0: con.mutable_values()[a_entry(r.rng)] = random_value(); break;
        case 1: {  // a range, marked as such
          const int first = a_entry(r.rng), last = std::min(a_nnz, first + 1 + step % 20);
          double* v = con.mutable_values(first, last);
          for (int k = first; k < last; ++k) v[k] = random_value();
          break;
        }
        case 2: {  // two disjoint single entries
          const int k1 = a_entry(r.rng), k2 = a_entry(r.rng);
          con.mutable_values(k1, k1 + 1)[k1] = random_value();
          con.mutable_values(k2, k2 + 1)[k2] = random_value();
          break;
        }
        case 3: {
          SparseMatrix A = con.A();
          for (int k = 0; k < a_nnz; ++k) A.valuePtr()[k] = random_value();
          con.UpdateCoefficients(A);
          break;
        }
        case 4: {
          const Eigen::VectorXd lo = Eigen::VectorXd::Constant(con.rows(), -value(r.rng) - 3);
          con.SetBounds(lo, -lo);
          break;
        }
        case 5: con.mutable_upper()[0] = 5 + value(r.rng); break;
        case 6: con.mutable_lower()[con.rows() - 1] = -5 + value(r.rng); break;
        case 7: cost.mutable_hessian_values()[p_entry(r.rng)] = random_value(); break;
        case 8: {
          SparseMatrix P = cost.P();
          for (int k = 0; k < p_nnz; ++k) P.valuePtr()[k] = random_value();
          cost.UpdateHessian(P);
          break;
        }
        case 9: cost.SetLinear(Eigen::VectorXd::Constant(cost.local_cols(), value(r.rng)),
                               value(r.rng));
          break;
        case 10: cost.mutable_linear()[0] = random_value(); break;
        case 11: cost.set_constant(value(r.rng)); break;
        case 12: {
          const double b = 1 + coin(r.rng);
          p.SetVariableBounds(r.y, Eigen::Vector3d::Constant(-b), Eigen::Vector3d::Constant(b));
          break;
        }
        default: break;  // nothing changed: the lowering must stay as it is
      }
    }
    const QpData& kept = p.LowerToQp();
    ExpectBitIdentical(kept, FreshLowering(p));  // same pattern (and values)
    ExpectMatchesReference(kept, ReferenceLowering(p));
    if (::testing::Test::HasFailure()) FAIL() << "at step " << step;
  }
}

TEST(ValueRefresh, OverlappingCostsAreResummedWhenEitherChanges) {
  LoweringFixture f;  // Q1 and Q2 both have (b, b): lowered P(2, 2) = 4 + 1
  EXPECT_EQ(f.p.LowerToQp().P.coeff(2, 2), 5);
  f.p.quadratic_cost("Q2").mutable_hessian_values()[0] = 2;  // Q2 (b, b)
  EXPECT_EQ(f.p.LowerToQp().P.coeff(2, 2), 6);
  f.p.quadratic_cost("Q1").mutable_hessian_values()[4] = 1;  // Q1 (b, b), last in CSC
  EXPECT_EQ(f.p.LowerToQp().P.coeff(2, 2), 3);
  EXPECT_EQ(f.p.LowerToQp().P.coeff(3, 3), 2);  // Q1's own entries unchanged
}

// The change marks are what LowerToQp sees: a pointer kept across a
// lowering writes unnoticed until its term is marked again.
TEST(ValueRefresh, WritesThroughAKeptPointerNeedAMark) {
  LoweringFixture f;
  LinearConstraint& l1 = f.p.linear_constraint("L1");
  QuadraticCost& q1 = f.p.quadratic_cost("Q1");
  double* a = l1.mutable_values();
  double* h = q1.mutable_hessian_values();
  auto upper = l1.mutable_upper();  // a view of the storage (fixed_size_ref.h)
  auto linear = q1.mutable_linear();
  f.p.LowerToQp();

  a[0] = 7;       // L1 (0, c0): lowered A(0, 3)
  h[0] = 9;       // Q1 (c0, c0): lowered P(3, 3)
  upper[1] = 6;   // lowered u[1]
  linear[0] = 4;  // Q1 q(c0): lowered q[3]
  const QpData& stale = f.p.LowerToQp();
  EXPECT_EQ(stale.A.coeff(0, 3), 1);  // documented: not seen without a mark
  EXPECT_EQ(stale.P.coeff(3, 3), 2);
  EXPECT_EQ(stale.u[1], 5);
  EXPECT_EQ(stale.q[3], 1);

  l1.MarkValuesChanged();
  q1.MarkHessianChanged();
  l1.MarkBoundsChanged();
  q1.MarkLinearChanged();
  const QpData& qp = f.p.LowerToQp();
  EXPECT_EQ(qp.A.coeff(0, 3), 7);
  EXPECT_EQ(qp.P.coeff(3, 3), 9);
  EXPECT_EQ(qp.u[1], 6);
  EXPECT_EQ(qp.q[3], 4);
  ExpectBitIdentical(qp, FreshLowering(f.p));

  a[3] = 8;  // L1 (1, a1): lowered A(1, 1); a ranged mark covering it
  l1.MarkValuesChanged(3, 4);
  EXPECT_EQ(f.p.LowerToQp().A.coeff(1, 1), 8);
}

TEST(ValueRefresh, ARangeOutsideTheValuesIsRejected) {
  LoweringFixture f;
  LinearConstraint& l1 = f.p.linear_constraint("L1");  // 4 nonzeros
  EXPECT_THROW(l1.MarkValuesChanged(-1, 2), std::invalid_argument);
  EXPECT_THROW(l1.MarkValuesChanged(3, 2), std::invalid_argument);
  EXPECT_THROW(l1.mutable_values(0, 5), std::invalid_argument);
  EXPECT_NO_THROW(l1.MarkValuesChanged(4, 4));  // empty
  EXPECT_NO_THROW(l1.mutable_values(0, 4));
}

// A structure change (a term added) lowers everything again.
TEST(ValueRefresh, ATermAddedAfterUpdatesLowersEverything) {
  LoweringFixture f;
  f.p.LowerToQp();
  f.p.quadratic_cost("Q2").mutable_hessian_values()[0] = 2;
  f.p.AddQuadraticCost("Q3", {f.b}, Sparse(Eigen::MatrixXd::Constant(1, 1, 1.5)),
                       Eigen::VectorXd::Constant(1, 0.5));
  const QpData& qp = f.p.LowerToQp();
  EXPECT_EQ(qp.P.coeff(2, 2), 4 + 2 + 1.5);
  ExpectBitIdentical(qp, FreshLowering(f.p));
}

}  // namespace
}  // namespace steplab::model
