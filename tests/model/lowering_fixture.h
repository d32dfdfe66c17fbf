// A small problem whose lowered QP is written out by hand in the tests:
// blocks a (2), b (1), c (2) at offsets 0, 2, 3; terms that list their blocks
// out of offset order; two quadratic costs overlapping on b (summed).
#ifndef STEPLAB_TESTS_MODEL_LOWERING_FIXTURE_H_
#define STEPLAB_TESTS_MODEL_LOWERING_FIXTURE_H_

#include <Eigen/Dense>

#include "model/problem.h"

namespace steplab::model::testing {

inline SparseMatrix Sparse(const Eigen::MatrixXd& dense) {
  SparseMatrix s = dense.sparseView();
  s.makeCompressed();
  return s;
}

inline constexpr double kInf = kInfinity;

struct LoweringFixture {
  Problem p;
  BlockId a, b, c;
  LoweringFixture() {
    a = p.AddVariables("a", 2, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1),
                       Eigen::Vector2d(0.5, -0.5));
    b = p.AddVariables("b", 1);
    c = p.AddVariables("c", 2, Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 10),
                       Eigen::Vector2d(1, 2));
    // L1 over {c, a}: local columns (c0, c1, a0, a1).
    Eigen::MatrixXd A1(2, 4);
    A1 << 1, 0, 2, 0,  //
        0, 3, 0, 4;
    p.AddLinearConstraint("L1", {c, a}, Sparse(A1), Eigen::Vector2d(-1, -kInf),
                          Eigen::Vector2d(1, 5));
    // L2 over {b}: 5 b = 2.
    p.AddLinearConstraint("L2", {b}, Sparse(Eigen::MatrixXd::Constant(1, 1, 5.0)),
                          Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Constant(1, 2.0));
    // Q1 over {c, b}: local (c0, c1, b0).
    Eigen::Matrix3d P1;
    P1 << 2, 1, 0.5,  //
        0, 3, 0,      //
        0, 0, 4;
    p.AddQuadraticCost("Q1", {c, b}, Sparse(P1), Eigen::Vector3d(1, 2, 3), 0.5);
    // Q2 over {b, a}: local (b0, a0, a1).
    Eigen::Matrix3d P2;
    P2 << 1, 0, 0,  //
        0, 1, 0.5,  //
        0, 0, 1;
    p.AddQuadraticCost("Q2", {b, a}, Sparse(P2), Eigen::Vector3d(-1, 0, 1), 0.25);
  }

  // The lowered QP, by hand, in the global layout x = (a0, a1, b, c0, c1).
  static Eigen::MatrixXd ExpectedP() {  // upper triangle
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(5, 5);
    P(0, 0) = 1;    // Q2 (a0, a0)
    P(0, 1) = 0.5;  // Q2 (a0, a1)
    P(1, 1) = 1;    // Q2 (a1, a1)
    P(2, 2) = 5;    // Q1 (b, b) = 4 plus Q2 (b, b) = 1
    P(2, 3) = 0.5;  // Q1 (c0, b), stored as (b, c0) in the upper triangle
    P(3, 3) = 2;    // Q1 (c0, c0)
    P(3, 4) = 1;    // Q1 (c0, c1)
    P(4, 4) = 3;    // Q1 (c1, c1)
    return P;
  }
  static Eigen::VectorXd ExpectedQ() {
    Eigen::VectorXd q(5);
    q << 0, 1, 3 - 1, 1, 2;
    return q;
  }
  static Eigen::MatrixXd ExpectedA() {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(8, 5);
    A(0, 3) = 1;  // L1 row 0: c0 + 2 a0
    A(0, 0) = 2;
    A(1, 4) = 3;  // L1 row 1: 3 c1 + 4 a1
    A(1, 1) = 4;
    A(2, 2) = 5;  // L2: 5 b
    A.bottomRows(5).setIdentity();
    return A;
  }
  static Eigen::VectorXd ExpectedL() {
    Eigen::VectorXd l(8);
    l << -1, -kInf, 2, -1, -1, -kInf, 0, 0;
    return l;
  }
  static Eigen::VectorXd ExpectedU() {
    Eigen::VectorXd u(8);
    u << 1, 5, 2, 1, 1, kInf, 10, 10;
    return u;
  }
};

}  // namespace steplab::model::testing

#endif  // STEPLAB_TESTS_MODEL_LOWERING_FIXTURE_H_
