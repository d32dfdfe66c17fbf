// The modelling layer's boundary (lib/model): values a user's own formulation
// passes in are checked when they enter. Each row of the table is one bad
// call; it must throw std::invalid_argument (API misuse) whose message names
// the block or term, and leave no half-built structure behind.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <ostream>
#include <string>
#include <vector>

#include "model/problem.h"
#include "model/qp_data.h"

namespace steplab::model {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

SparseMatrix Dense(int rows, int cols, double value) {
  SparseMatrix M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M.insert(i, j) = value;
  M.makeCompressed();
  return M;
}

SparseMatrix Identity(int n, double value = 1.0) {
  SparseMatrix M(n, n);
  for (int i = 0; i < n; ++i) M.insert(i, i) = value;
  M.makeCompressed();
  return M;
}

Eigen::VectorXd Vec(std::vector<double> v) {
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// A problem with one block "x" of size 2 and one term of each kind, for the
// cases that update existing terms.
struct Fixture {
  Problem p;
  BlockId x = p.AddVariables("x", 2);
  LinearConstraint& row = p.AddLinearConstraint("row", {x}, Dense(1, 2, 1.0), Vec({0}), Vec({1}));
  QuadraticCost& cost = p.AddQuadraticCost("cost", {x}, Identity(2), Vec({0, 0}));
};

struct BadCall {
  const char* name;
  const char* fragment;  // the message must contain it
  std::function<void(Fixture&)> call;
};

void PrintTo(const BadCall& c, std::ostream* os) { *os << c.name; }

const std::vector<BadCall>& BadCalls() {
  static const std::vector<BadCall> calls = {
      {"block of size 0", "size 0", [](Fixture& f) { f.p.AddVariables("y", 0); }},
      {"block of negative size", "size -3", [](Fixture& f) { f.p.AddVariables("y", -3); }},
      {"empty block name", "empty block name", [](Fixture& f) { f.p.AddVariables("", 1); }},
      {"duplicate block", "duplicate block 'x'", [](Fixture& f) { f.p.AddVariables("x", 1); }},
      {"NaN lower bound", "'y'",
       [](Fixture& f) { f.p.AddVariables("y", 2, Vec({kNaN, 0}), Vec({1, 1}), Vec({0, 0})); }},
      {"NaN upper bound", "'y'",
       [](Fixture& f) { f.p.AddVariables("y", 2, Vec({0, 0}), Vec({1, kNaN}), Vec({0, 0})); }},
      {"lower > upper", "'y'",
       [](Fixture& f) { f.p.AddVariables("y", 1, Vec({2}), Vec({1}), Vec({1.5})); }},
      {"bounds of the wrong size", "'y'",
       [](Fixture& f) { f.p.AddVariables("y", 2, Vec({0}), Vec({1}), Vec({0, 0})); }},
      {"initial value Inf", "'y'",
       [](Fixture& f) { f.p.AddVariables("y", 1, Vec({-kInf}), Vec({kInf}), Vec({kInf})); }},
      {"initial values of the wrong size", "'y'",
       [](Fixture& f) { f.p.AddVariables("y", 2, Vec({0, 0}), Vec({1, 1}), Vec({0})); }},
      {"SetVariableBounds NaN", "'x'",
       [](Fixture& f) { f.p.SetVariableBounds(f.x, Vec({kNaN, 0}), Vec({1, 1})); }},
      {"SetVariableBounds wrong size", "'x'",
       [](Fixture& f) { f.p.SetVariableBounds(f.x, Vec({0}), Vec({1})); }},
      {"SetInitialValues NaN", "'x'",
       [](Fixture& f) { f.p.SetInitialValues(f.x, Vec({0, kNaN})); }},
      {"unknown block id", "unknown block id 7",
       [](Fixture& f) { f.p.AddLinearConstraint("c", {7}, Dense(1, 1, 1), Vec({0}), Vec({0})); }},
      {"term over no block", "at least one block",
       [](Fixture& f) { f.p.AddLinearConstraint("c", {}, Dense(1, 0, 1), Vec({0}), Vec({0})); }},
      {"block twice in a term", "listed twice",
       [](Fixture& f) {
         f.p.AddLinearConstraint("c", {f.x, f.x}, Dense(1, 4, 1), Vec({0}), Vec({0}));
       }},
      {"A with the wrong number of columns", "'c'",
       [](Fixture& f) { f.p.AddLinearConstraint("c", {f.x}, Dense(1, 3, 1), Vec({0}), Vec({0})); }},
      {"row bounds of the wrong size", "'c'",
       [](Fixture& f) {
         f.p.AddLinearConstraint("c", {f.x}, Dense(2, 2, 1), Vec({0}), Vec({0}));
       }},
      {"NaN in A", "'c'",
       [](Fixture& f) { f.p.AddLinearConstraint("c", {f.x}, Dense(1, 2, kNaN), Vec({0}), Vec({0})); }},
      {"Inf in A", "'c'",
       [](Fixture& f) { f.p.AddLinearConstraint("c", {f.x}, Dense(1, 2, kInf), Vec({0}), Vec({0})); }},
      {"NaN row bound", "'c'",
       [](Fixture& f) {
         f.p.AddLinearConstraint("c", {f.x}, Dense(1, 2, 1), Vec({kNaN}), Vec({0}));
       }},
      {"row lower > upper", "'c'",
       [](Fixture& f) { f.p.AddLinearConstraint("c", {f.x}, Dense(1, 2, 1), Vec({1}), Vec({0})); }},
      {"duplicate linear constraint", "duplicate linear constraint 'row'",
       [](Fixture& f) {
         f.p.AddLinearConstraint("row", {f.x}, Dense(1, 2, 1), Vec({0}), Vec({0}));
       }},
      {"P of the wrong size", "'q2'",
       [](Fixture& f) { f.p.AddQuadraticCost("q2", {f.x}, Identity(3), Vec({0, 0})); }},
      {"q of the wrong size", "'q2'",
       [](Fixture& f) { f.p.AddQuadraticCost("q2", {f.x}, Identity(2), Vec({0, 0, 0})); }},
      {"NaN in P", "'q2'",
       [](Fixture& f) { f.p.AddQuadraticCost("q2", {f.x}, Identity(2, kNaN), Vec({0, 0})); }},
      {"NaN in q", "'q2'",
       [](Fixture& f) { f.p.AddQuadraticCost("q2", {f.x}, Identity(2), Vec({kNaN, 0})); }},
      {"NaN constant", "'q2'",
       [](Fixture& f) { f.p.AddQuadraticCost("q2", {f.x}, Identity(2), Vec({0, 0}), kNaN); }},
      {"P with a lower-triangle entry", "'q2'",
       [](Fixture& f) { f.p.AddQuadraticCost("q2", {f.x}, Dense(2, 2, 1), Vec({0, 0})); }},
      {"duplicate quadratic cost", "duplicate quadratic cost 'cost'",
       [](Fixture& f) { f.p.AddQuadraticCost("cost", {f.x}, Identity(2), Vec({0, 0})); }},
      {"SetBounds NaN", "'row'", [](Fixture& f) { f.row.SetBounds(Vec({kNaN}), Vec({1})); }},
      {"SetBounds lower > upper", "'row'", [](Fixture& f) { f.row.SetBounds(Vec({2}), Vec({1})); }},
      {"SetBounds wrong size", "'row'", [](Fixture& f) { f.row.SetBounds(Vec({0, 0}), Vec({1, 1})); }},
      {"UpdateCoefficients NaN", "'row'",
       [](Fixture& f) { f.row.UpdateCoefficients(Dense(1, 2, kNaN)); }},
      {"UpdateCoefficients other pattern", "'row'",
       [](Fixture& f) { f.row.UpdateCoefficients(Dense(2, 2, 1.0)); }},
      {"UpdateHessian NaN", "'cost'", [](Fixture& f) { f.cost.UpdateHessian(Identity(2, kNaN)); }},
      {"UpdateHessian other pattern", "'cost'",
       [](Fixture& f) { f.cost.UpdateHessian(Dense(2, 2, 1.0)); }},
      {"SetLinear Inf", "'cost'", [](Fixture& f) { f.cost.SetLinear(Vec({kInf, 0})); }},
      {"SetLinear wrong size", "'cost'", [](Fixture& f) { f.cost.SetLinear(Vec({0})); }},
      {"SetLinear NaN constant", "'cost'", [](Fixture& f) { f.cost.SetLinear(Vec({0, 0}), kNaN); }},
  };
  return calls;
}

class BadModelCall : public testing::TestWithParam<BadCall> {};

TEST_P(BadModelCall, ThrowsInvalidArgumentNamingTheTerm) {
  Fixture f;
  const int blocks = f.p.num_blocks(), variables = f.p.num_variables();
  const int rows = f.p.num_linear_rows(), costs = f.p.num_quadratic_costs();
  const auto version = f.p.structure_version();
  try {
    GetParam().call(f);
    ADD_FAILURE() << "accepted: " << GetParam().name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().fragment), std::string::npos)
        << "expected '" << GetParam().fragment << "' in: " << e.what();
  }
  // Nothing half-added.
  EXPECT_EQ(f.p.num_blocks(), blocks);
  EXPECT_EQ(f.p.num_variables(), variables);
  EXPECT_EQ(f.p.num_linear_rows(), rows);
  EXPECT_EQ(f.p.num_quadratic_costs(), costs);
  EXPECT_EQ(f.p.structure_version(), version);
  // And the problem still lowers to a valid QP.
  EXPECT_NO_THROW(ValidateQpData(f.p.LowerToQp(), "after a rejected call"));
}

std::string CaseName(const testing::TestParamInfo<BadCall>& info) {
  std::string s = info.param.name;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Table, BadModelCall, testing::ValuesIn(BadCalls()), CaseName);

// The standard form handed to QP back-ends (model::ValidateQpData).
QpData SmallQp() {
  QpData qp;
  qp.P = Identity(2);
  qp.q = Vec({1, -1});
  qp.A = Dense(1, 2, 1.0);
  qp.l = Vec({-1});
  qp.u = Vec({1});
  return qp;
}

TEST(QpData, ValidSmallQpPasses) { EXPECT_NO_THROW(ValidateQpData(SmallQp(), "small")); }

TEST(QpData, InconsistentOrNonFiniteDataIsRejected) {
  const std::vector<std::pair<const char*, std::function<void(QpData&)>>> cases = {
      {"q longer than P", [](QpData& qp) { qp.q = Vec({1, 2, 3}); }},
      {"P not square", [](QpData& qp) { qp.P = Dense(2, 3, 0.0); }},
      {"A with the wrong columns", [](QpData& qp) { qp.A = Dense(1, 3, 1.0); }},
      {"l shorter than A's rows", [](QpData& qp) { qp.l = Vec({}); }},
      {"u longer than A's rows", [](QpData& qp) { qp.u = Vec({1, 1}); }},
      {"NaN in P", [](QpData& qp) { qp.P.coeffRef(0, 0) = kNaN; }},
      {"Inf in A", [](QpData& qp) { qp.A.coeffRef(0, 1) = kInf; }},
      {"NaN in q", [](QpData& qp) { qp.q[1] = kNaN; }},
      {"NaN in l", [](QpData& qp) { qp.l[0] = kNaN; }},
      {"NaN in r", [](QpData& qp) { qp.r = kNaN; }},
      {"l > u", [](QpData& qp) { qp.l[0] = 2; }},
      {"l = u = +inf", [](QpData& qp) { qp.l[0] = qp.u[0] = kInf; }},
      {"l = u = +1e20", [](QpData& qp) { qp.l[0] = qp.u[0] = kInfinity; }},
      {"l = u = -inf", [](QpData& qp) { qp.l[0] = qp.u[0] = -kInf; }},
      {"P lower triangle", [](QpData& qp) { qp.P = Dense(2, 2, 1.0); }},
  };
  for (const auto& [name, change] : cases) {
    SCOPED_TRACE(name);
    QpData qp = SmallQp();
    change(qp);
    try {
      ValidateQpData(qp, "the_qp");
      ADD_FAILURE() << "accepted: " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("the_qp"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace steplab::model
