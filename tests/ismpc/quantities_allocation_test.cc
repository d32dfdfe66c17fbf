// The per-tick path of the quantity API allocates nothing after the first
// tick, in every formulation: setting parameters, IsmpcProblem::Update (which
// refreshes the quantities and re-syncs the user constraints), an explicit
// SyncUserTerms, evaluating the expressions and lowering the QP.
// Its own executable: counting_malloc.h wraps malloc and operator new.
#include <gtest/gtest.h>

#include <vector>

#include "counting_malloc.h"
#include "ismpc/ismpc_problem.h"
#include "model/problem.h"
#include "seed_tick.h"

namespace steplab::ismpc {
namespace {

using test_support::CountAllocations;

TEST(IsmpcQuantitiesAllocations, NoneAfterTheFirstTick) {
  for (const Formulation f :
       {Formulation::kCondensed, Formulation::kSparse, Formulation::kOffset}) {
    testing::SeedTick t(TailKind::kAnticipative, 1.0, 3.2);
    IsmpcProblem qp(t.Config(f));
    std::vector<Row> rows;
    for (int i = 10; i <= t.C; i += 10) {
      rows.emplace_back(ComVelocityAt(i, Axis::kX));
      rows.emplace_back(DcmAt(i, Axis::kY));
      rows.emplace_back(ZmpVelocityAt(i - 1, Axis::kY));
    }
    rows.emplace_back(std::vector<QuantityTerm>{{1.0, Footstep(1, Axis::kY)},
                                                {-1.0, Footstep(0, Axis::kY)}});
    const int R = static_cast<int>(rows.size());
    Parameter& v = qp.AddParameter("v_max", 1.0);
    UserConstraint& c = qp.AddLinearConstraint("limits", rows,
                                               Bound::Scaled(v, -Eigen::VectorXd::Ones(R)),
                                               Bound::Scaled(v, Eigen::VectorXd::Ones(R)));
    const AffineExpression& com = qp.Expression(ComAt(t.C, Axis::kX));
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(qp.problem().num_variables(), 0.01);
    long during = 0;
    double sum = 0;
    for (int tick = 0; tick < 60; ++tick) {
      t.At(0.02 * tick, {0.01 * tick, 0.0}, {0.01 * tick + 0.02, 0.01});
      IsmpcTick data = t.Tick();
      data.com = {0.01 * tick, 0.001};
      data.com_velocity = {0.2, -0.05};
      const long n = CountAllocations([&] {
        v.Set(1.0 + 0.01 * tick);
        qp.Update(data);
        v.Set(1.5);
        qp.SyncUserTerms();
        qp.problem().LowerToQp();
        sum += com.Evaluate(x) + c.RowValue(0, x) + c.upper(0);
      });
      if (tick > 0) during += n;
    }
    EXPECT_EQ(during, 0) << ToString(f);
    EXPECT_EQ(c.term().upper()[R - 1], 1.5);  // the calls did their work
    EXPECT_TRUE(std::isfinite(sum));
  }
}

}  // namespace
}  // namespace steplab::ismpc
