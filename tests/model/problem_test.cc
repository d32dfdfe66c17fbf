// The modelling layer's bookkeeping and its QP view: blocks, terms, lowering
// to (P, q, A, l, u) against hand-built matrices, bounds, value updates on a
// fixed structure.
#include "model/problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "lowering_fixture.h"
#include "model/qp_data.h"

namespace steplab::model {
namespace {

using testing::LoweringFixture;
using testing::Sparse;

TEST(Blocks, OffsetsSizesAndNames) {
  Problem p;
  EXPECT_EQ(p.AddVariables("com", 3), 0);
  EXPECT_EQ(p.AddVariables("zmp", 2), 1);
  EXPECT_EQ(p.AddVariables("steps", 4), 2);
  EXPECT_EQ(p.num_blocks(), 3);
  EXPECT_EQ(p.num_variables(), 9);
  EXPECT_EQ(p.block(0).offset, 0);
  EXPECT_EQ(p.block(1).offset, 3);
  EXPECT_EQ(p.block(2).offset, 5);
  EXPECT_EQ(p.block(2).size, 4);
  EXPECT_EQ(p.block_id("zmp"), 1);
  EXPECT_EQ(p.block(1).name, "zmp");
  // Defaults: no bounds, zero start.
  EXPECT_TRUE(IsInfiniteBound(p.block(0).lower[0]));
  EXPECT_TRUE(IsInfiniteBound(p.block(0).upper[2]));
  EXPECT_EQ(p.block(0).initial, Eigen::Vector3d::Zero());
}

TEST(Blocks, BadBlocksAreRejected) {
  Problem p;
  p.AddVariables("x", 2);
  EXPECT_THROW(p.AddVariables("x", 1), std::invalid_argument);   // duplicate
  EXPECT_THROW(p.AddVariables("", 1), std::invalid_argument);    // no name
  EXPECT_THROW(p.AddVariables("y", 0), std::invalid_argument);   // empty
  EXPECT_THROW(p.AddVariables("y", 2, Eigen::Vector2d(0, 2), Eigen::Vector2d(1, 1),
                              Eigen::Vector2d::Zero()),
               std::invalid_argument);  // lower > upper
  EXPECT_THROW(p.AddVariables("y", 2, Eigen::Vector2d(0, NAN), Eigen::Vector2d(1, 1),
                              Eigen::Vector2d::Zero()),
               std::invalid_argument);  // NaN
  EXPECT_THROW(p.AddVariables("y", 2, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1),
                              Eigen::Vector3d::Zero()),
               std::invalid_argument);  // initial size
  EXPECT_THROW(p.block_id("nope"), std::invalid_argument);
  EXPECT_THROW(p.block(7), std::invalid_argument);
  EXPECT_EQ(p.num_blocks(), 1);
}

TEST(Blocks, BadTermsAreRejected) {
  Problem p;
  const auto x = p.AddVariables("x", 2), y = p.AddVariables("y", 1);
  const SparseMatrix row = Sparse(Eigen::RowVector3d(1, 1, 1));
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(1);
  EXPECT_THROW(p.AddLinearConstraint("r", {x, x}, row, one, one), std::invalid_argument);
  EXPECT_THROW(p.AddLinearConstraint("r", {x}, row, one, one), std::invalid_argument);  // cols
  EXPECT_THROW(p.AddLinearConstraint("r", {}, row, one, one), std::invalid_argument);
  EXPECT_THROW(p.AddLinearConstraint("r", {x, 5}, row, one, one), std::invalid_argument);
  EXPECT_THROW(p.AddLinearConstraint("r", {x, y}, row, one, Eigen::VectorXd::Zero(1)),
               std::invalid_argument);  // l > u
  p.AddLinearConstraint("r", {x, y}, row, one, one);
  EXPECT_THROW(p.AddLinearConstraint("r", {x, y}, row, one, one), std::invalid_argument);
  // A quadratic cost takes the upper triangle only.
  Eigen::Matrix2d full;
  full << 1, 1, 1, 1;
  EXPECT_THROW(p.AddQuadraticCost("q", {x}, Sparse(full), Eigen::Vector2d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(p.AddQuadraticCost("q", {x}, Sparse(Eigen::Matrix2d::Identity()),
                                  Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(p.linear_constraint("missing"), std::invalid_argument);
  EXPECT_THROW(p.quadratic_cost("missing"), std::invalid_argument);
  EXPECT_EQ(p.num_linear_constraints(), 1);
}

TEST(Blocks, RowOffsetsAndBlockValues) {
  LoweringFixture f;
  EXPECT_EQ(f.p.linear_row_offset("L1"), 0);
  EXPECT_EQ(f.p.linear_row_offset("L2"), 2);
  EXPECT_EQ(f.p.num_linear_rows(), 3);
  EXPECT_EQ(f.p.nlp_num_rows(), 3);
  Solution s;
  s.x.resize(5);
  s.x << 1, 2, 3, 4, 5;
  EXPECT_EQ(BlockValue(f.p, s, "b")[0], 3);
  EXPECT_EQ(BlockValue(f.p, s, "c"), Eigen::Vector2d(4, 5));
  // A view, not a copy.
  EXPECT_EQ(BlockValue(f.p, s, "c").data(), s.x.data() + 3);
  s.x.resize(4);
  EXPECT_THROW(BlockValue(f.p, s, "c"), std::invalid_argument);
}

TEST(ProblemType, LpQpNlp) {
  Problem p;
  const auto x = p.AddVariables("x", 2);
  p.AddQuadraticCost("linear", {x}, SparseMatrix(2, 2), Eigen::Vector2d(1, 1));
  EXPECT_EQ(p.type(), ProblemType::kLP);
  p.AddQuadraticCost("quadratic", {x}, Sparse(Eigen::Matrix2d::Identity()),
                     Eigen::Vector2d::Zero());
  EXPECT_EQ(p.type(), ProblemType::kQP);
  EXPECT_STREQ(ToString(p.type()), "QP");
}

TEST(Lowering, MatchesHandBuiltMatrices) {
  LoweringFixture f;
  ASSERT_EQ(f.p.type(), ProblemType::kQP);
  const QpData& qp = f.p.LowerToQp();
  ValidateQpData(qp, "lowered");
  ASSERT_EQ(qp.n(), 5);
  ASSERT_EQ(qp.m(), 8);
  EXPECT_EQ(Eigen::MatrixXd(qp.P), LoweringFixture::ExpectedP());
  EXPECT_EQ(qp.q, LoweringFixture::ExpectedQ());
  EXPECT_DOUBLE_EQ(qp.r, 0.75);
  EXPECT_EQ(Eigen::MatrixXd(qp.A), LoweringFixture::ExpectedA());
  EXPECT_EQ(qp.l, LoweringFixture::ExpectedL());
  EXPECT_EQ(qp.u, LoweringFixture::ExpectedU());
  // P holds one entry per structural nonzero (the b-b entries merged).
  EXPECT_EQ(qp.P.nonZeros(), 8);
  EXPECT_EQ(qp.A.nonZeros(), 5 + 5);
}

TEST(Lowering, ObjectiveOfTheLoweredQpEqualsTheTermsSum) {
  LoweringFixture f;
  const QpData& qp = f.p.LowerToQp();
  Eigen::VectorXd x(5);
  x << 0.3, -0.7, 1.1, 2.0, -0.4;
  // Term by term in their local spaces.
  const Eigen::Vector3d x1(x[3], x[4], x[2]), x2(x[2], x[0], x[1]);
  double expected = 0;
  for (int t = 0; t < 2; ++t) {
    const QuadraticCost& c = f.p.quadratic_cost(t);
    const Eigen::Vector3d& xl = t == 0 ? x1 : x2;
    const Eigen::Matrix3d P = Eigen::MatrixXd(c.P()).selfadjointView<Eigen::Upper>();
    expected += 0.5 * xl.dot(P * xl) + c.q().dot(xl) + c.c();
  }
  EXPECT_NEAR(QpObjective(qp, x), expected, 1e-12);
}

TEST(Lowering, NlpProblemCannotBeLowered) {
  class Square : public NonlinearCost {
   public:
    explicit Square(BlockId b) : NonlinearCost("square", {b}) {}
    double Evaluate(const Eigen::VectorXd& x) const override { return x.squaredNorm(); }
    void FillGradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) const override {
      g = 2 * x;
    }
  };
  Problem p;
  EXPECT_THROW(p.LowerToQp(), std::logic_error);  // no variables
  const auto x = p.AddVariables("x", 1);
  p.AddNonlinearCost(std::make_shared<Square>(x));
  EXPECT_EQ(p.type(), ProblemType::kNLP);
  EXPECT_THROW(p.LowerToQp(), std::logic_error);
}

TEST(Bounds, VariableAndRowBoundsReachTheLoweredQp) {
  LoweringFixture f;
  f.p.LowerToQp();
  f.p.SetVariableBounds(f.b, Eigen::VectorXd::Constant(1, -3), Eigen::VectorXd::Constant(1, 4));
  f.p.linear_constraint("L1").SetBounds(Eigen::Vector2d(-2, 0), Eigen::Vector2d(2, 0));
  const QpData& qp = f.p.LowerToQp();
  EXPECT_EQ(qp.l[5], -3);
  EXPECT_EQ(qp.u[5], 4);
  EXPECT_EQ(qp.l.head(2), Eigen::Vector2d(-2, 0));
  EXPECT_EQ(qp.u.head(2), Eigen::Vector2d(2, 0));
  // Bad bounds are rejected and leave the old ones.
  EXPECT_THROW(f.p.SetVariableBounds(f.b, Eigen::VectorXd::Constant(1, 5),
                                     Eigen::VectorXd::Constant(1, 4)),
               std::invalid_argument);
  EXPECT_THROW(f.p.linear_constraint("L1").SetBounds(Eigen::Vector3d::Zero(),
                                                     Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(f.p.SetVariableBounds(9, Eigen::VectorXd(), Eigen::VectorXd()),
               std::invalid_argument);
  EXPECT_EQ(f.p.LowerToQp().u[5], 4);
  // Infinite bounds may be given as ±inf as well as ±kInfinity.
  const double inf = std::numeric_limits<double>::infinity();
  f.p.SetVariableBounds(f.b, Eigen::VectorXd::Constant(1, -inf), Eigen::VectorXd::Constant(1, inf));
  EXPECT_TRUE(IsInfiniteBound(f.p.LowerToQp().l[5]));
}

TEST(ValueUpdates, NewValuesWithoutRebuildingTheStructure) {
  LoweringFixture f;
  const QpData& first = f.p.LowerToQp();
  const double* p_values = first.P.valuePtr();
  const int* a_rows = first.A.innerIndexPtr();
  const auto version = f.p.structure_version();

  // New coefficients for L1 on the same pattern, new q and P values for Q1.
  Eigen::MatrixXd A1(2, 4);
  A1 << 7, 0, 8, 0,  //
      0, 9, 0, 10;
  f.p.linear_constraint("L1").UpdateCoefficients(Sparse(A1));
  f.p.quadratic_cost("Q1").SetLinear(Eigen::Vector3d(0, 0, 0), 2.0);
  f.p.quadratic_cost("Q1").mutable_hessian_values()[0] = 20;  // (c0, c0)
  f.p.SetInitialValues(f.a, Eigen::Vector2d(0, 0));

  const QpData& qp = f.p.LowerToQp();
  EXPECT_EQ(f.p.structure_version(), version);
  EXPECT_EQ(&qp, &first);
  EXPECT_EQ(qp.P.valuePtr(), p_values);  // same arrays: nothing rebuilt
  EXPECT_EQ(qp.A.innerIndexPtr(), a_rows);
  Eigen::MatrixXd A = LoweringFixture::ExpectedA();
  A(0, 3) = 7;
  A(0, 0) = 8;
  A(1, 4) = 9;
  A(1, 1) = 10;
  EXPECT_EQ(Eigen::MatrixXd(qp.A), A);
  Eigen::MatrixXd P = LoweringFixture::ExpectedP();
  P(3, 3) = 20;
  EXPECT_EQ(Eigen::MatrixXd(qp.P), P);
  Eigen::VectorXd q(5);
  q << 0, 1, -1, 0, 0;  // only Q2's q remains
  EXPECT_EQ(qp.q, q);
  EXPECT_DOUBLE_EQ(qp.r, 2.25);
}

TEST(ValueUpdates, ADifferentPatternIsRejected) {
  LoweringFixture f;
  Eigen::MatrixXd A1(2, 4);
  A1 << 1, 1, 2, 0,  // (0, 1) is not in the declared pattern
      0, 3, 0, 4;
  EXPECT_THROW(f.p.linear_constraint("L1").UpdateCoefficients(Sparse(A1)), std::invalid_argument);
  // Explicit zeros keep their place in the pattern.
  SparseMatrix same = f.p.linear_constraint("L1").A();
  same.valuePtr()[0] = 0.0;  // an explicit zero at (0, 0)
  EXPECT_NO_THROW(f.p.linear_constraint("L1").UpdateCoefficients(same));
  EXPECT_EQ(f.p.LowerToQp().A.nonZeros(), 10);
  EXPECT_EQ(f.p.LowerToQp().A.coeff(0, 3), 0.0);
  EXPECT_THROW(f.p.quadratic_cost("Q1").UpdateHessian(Sparse(Eigen::Matrix3d::Identity())),
               std::invalid_argument);
  EXPECT_THROW(f.p.quadratic_cost("Q1").SetLinear(Eigen::Vector2d::Zero()),
               std::invalid_argument);
  SparseMatrix nan = f.p.linear_constraint("L1").A();
  nan.valuePtr()[1] = NAN;
  EXPECT_THROW(f.p.linear_constraint("L1").UpdateCoefficients(nan), std::invalid_argument);
}

TEST(ValueUpdates, StructureVersionChangesOnlyWithStructure) {
  Problem p, q;
  const auto v0 = p.structure_version();
  const auto x = p.AddVariables("x", 2);
  const auto v1 = p.structure_version();
  EXPECT_NE(v1, v0);
  p.SetVariableBounds(x, Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones());
  EXPECT_EQ(p.structure_version(), v1);
  p.AddQuadraticCost("c", {x}, Sparse(Eigen::Matrix2d::Identity()), Eigen::Vector2d::Zero());
  EXPECT_NE(p.structure_version(), v1);
  // Two problems never share a version.
  q.AddVariables("x", 2);
  EXPECT_NE(q.structure_version(), p.structure_version());
  EXPECT_NE(q.structure_version(), v1);
}

TEST(QpResiduals, AtAKnownSolution) {
  // min ½‖x‖² − x0 s.t. x0 ≤ 0.5: x = (0.5, 0), y = 0.5 on the row.
  QpData qp;
  qp.P = Sparse(Eigen::Matrix2d::Identity());
  qp.q = Eigen::Vector2d(-1, 0);
  qp.A = Sparse(Eigen::RowVector2d(1, 0));
  qp.l = Eigen::VectorXd::Constant(1, -kInfinity);
  qp.u = Eigen::VectorXd::Constant(1, 0.5);
  const QpResiduals r =
      ComputeQpResiduals(qp, Eigen::Vector2d(0.5, 0), Eigen::VectorXd::Constant(1, 0.5));
  EXPECT_NEAR(r.primal, 0, 1e-15);
  EXPECT_NEAR(r.dual, 0, 1e-15);
  EXPECT_NEAR(r.gap, 0, 1e-15);
  const QpResiduals bad =
      ComputeQpResiduals(qp, Eigen::Vector2d(0.7, 0), Eigen::VectorXd::Constant(1, 0.5));
  EXPECT_NEAR(bad.primal, 0.2, 1e-15);
  EXPECT_NEAR(bad.dual, 0.2, 1e-15);
}

// Accessors cannot resize: a bounds or linear-term view of the wrong size
// throws (naming the term) and leaves the term as it was; the right size
// writes in place and reaches the lowered QP.
TEST(Accessors, AViewOfTheWrongSizeThrowsAndResizesNothing) {
  LoweringFixture f;
  LinearConstraint& l1 = f.p.linear_constraint("L1");  // 2 rows
  static_assert(!std::is_convertible_v<decltype(l1.mutable_lower()), Eigen::VectorXd&>,
                "a bounds accessor must not hand out the resizable vector");
  f.p.LowerToQp();
  try {
    l1.mutable_lower() = Eigen::VectorXd(1);
    ADD_FAILURE() << "a 1-entry assignment to a 2-row constraint was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'L1'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(l1.mutable_upper() = Eigen::VectorXd::Zero(3), std::invalid_argument);
  EXPECT_THROW(l1.mutable_upper() += Eigen::VectorXd::Zero(3), std::invalid_argument);
  EXPECT_THROW(l1.mutable_upper()[2] = 1, std::out_of_range);
  EXPECT_THROW(l1.SetBounds(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
  EXPECT_EQ(l1.lower().size(), 2);
  EXPECT_EQ(l1.upper().size(), 2);
  EXPECT_EQ(l1.lower(), Eigen::Vector2d(-1, -kInfinity));
  EXPECT_EQ(l1.upper(), Eigen::Vector2d(1, 5));
  QuadraticCost& q1 = f.p.quadratic_cost("Q1");  // 3 local columns
  EXPECT_THROW(q1.mutable_linear() = Eigen::Vector2d::Zero(), std::invalid_argument);
  EXPECT_EQ(q1.q(), Eigen::Vector3d(1, 2, 3));

  l1.mutable_upper() = Eigen::Vector2d(3, 4);
  l1.mutable_lower().setConstant(-2);
  q1.mutable_linear()[0] = 7;
  const QpData& qp = f.p.LowerToQp();
  EXPECT_EQ(qp.u.head(2), Eigen::Vector2d(3, 4));
  EXPECT_EQ(qp.l.head(2), Eigen::Vector2d(-2, -2));
  EXPECT_EQ(qp.q[3], 7);  // Q1's c0 is global column 3
}

// Terms a formulation seals are its own: the non-const name lookups refuse
// them (std::logic_error naming the term and its owner), the const ones
// read them, and terms added later stay the user's.
TEST(Ownership, SealedTermsCannotBeWrittenThroughNameLookups) {
  LoweringFixture f;
  f.p.SealTerms("the test formulation");
  try {
    f.p.linear_constraint("L1");
    ADD_FAILURE() << "a sealed term was handed out writable";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'L1'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("belongs to the test formulation"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(f.p.quadratic_cost("Q2"), std::logic_error);
  EXPECT_THROW(f.p.linear_constraint("missing"), std::invalid_argument);
  const Problem& read = f.p;
  EXPECT_EQ(read.linear_constraint("L1").rows(), 2);
  EXPECT_EQ(read.quadratic_cost("Q2").owner(), "the test formulation");

  LinearConstraint& mine =
      f.p.AddLinearConstraint("mine", {f.b}, Sparse(Eigen::MatrixXd::Ones(1, 1)),
                              Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1));
  EXPECT_TRUE(mine.owner().empty());
  EXPECT_EQ(&f.p.linear_constraint("mine"), &mine);  // the handle is the term
  f.p.AddLinearConstraint("more", {f.b}, Sparse(Eigen::MatrixXd::Ones(1, 1)),
                          Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1));
  EXPECT_EQ(&f.p.linear_constraint("mine"), &mine);  // stable across additions
  f.p.SealTerms("a second formulation");            // seals only the unsealed
  EXPECT_EQ(read.linear_constraint("L1").owner(), "the test formulation");
  EXPECT_EQ(mine.owner(), "a second formulation");
  EXPECT_THROW(f.p.SealTerms(""), std::invalid_argument);
}

}  // namespace
}  // namespace steplab::model
