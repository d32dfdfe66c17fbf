// IsmpcProblem allocates nothing per tick after the first, in every
// formulation: Update, SetInitialGuess, the lowering and ZmpVelocities, and
// the swing foot's reach (FirstStepReach, EarliestReachableImpact).
// Its own executable: it replaces the global operator new to count.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "ismpc/ismpc_problem.h"
#include "ismpc/step_reach.h"
#include "model/problem.h"
#include "seed_tick.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace steplab::ismpc {
namespace {

TEST(IsmpcProblemAllocations, NoneAfterTheFirstTick) {
  for (const Formulation f :
       {Formulation::kCondensed, Formulation::kSparse, Formulation::kOffset}) {
    testing::SeedTick t(TailKind::kAnticipative, 1.0, 3.2);
    IsmpcProblemConfig config;
    config.control_samples = t.C;
    config.max_footsteps = t.layout.max_adaptable();
    config.formulation = f;
    config.robot = t.robot;
    IsmpcProblem qp(config);
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(t.C, 0.1);
    Eigen::VectorXd ux(t.C), uy(t.C);
    model::Solution sol;
    sol.x = Eigen::VectorXd::Zero(qp.problem().num_variables());
    long during = 0;
    double last_earliest = 0;
    for (int tick = 0; tick < 120; ++tick) {
      const double t_k = 0.02 * tick;
      t.At(t_k, {0.01 * tick, 0.0}, {0.01 * tick + 0.02, 0.01});  // allocation-free itself
      sim::SwingFootState swing;  // measured on odd ticks: slot 0's reach changes
      swing.active = tick % 2 == 1;
      swing.target_step = t.layout.first_adaptable();
      swing.position = {0.01 * tick, 0.1};
      swing.velocity = {0.5, 0.0};
      const long before = g_allocations.load();
      t.reach = FirstStepReach(t.layout, t.plan, swing, t_k, walk::SwingLimitsOf(t.robot));
      const double earliest = EarliestReachableImpact(t.plan, swing.target_step, swing, t_k,
                                                      walk::SwingLimitsOf(t.robot));
      const IsmpcTick data = t.Tick();
      qp.Update(data);
      qp.SetInitialGuess(data, u, u);
      qp.problem().LowerToQp();
      qp.problem().NlpInitialPoint(sol.x.data());
      qp.ZmpVelocities(sol, data, &ux, &uy);
      if (tick > 0) during += g_allocations.load() - before;
      last_earliest = earliest;
    }
    EXPECT_EQ(during, 0) << ToString(f);
    EXPECT_NEAR(ux[0], 0.1, 1e-9) << ToString(f);  // the calls did their work
    EXPECT_TRUE(std::isfinite(last_earliest)) << ToString(f);
  }
}

}  // namespace
}  // namespace steplab::ismpc
