// IsmpcProblem allocates nothing per tick after the first, in every
// formulation: Update, SetInitialGuess, the lowering and ZmpVelocities.
// Its own executable: it replaces the global operator new to count.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "ismpc/ismpc_problem.h"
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
    for (int tick = 0; tick < 120; ++tick) {
      const double t_k = 0.02 * tick;
      t.At(t_k, {0.01 * tick, 0.0}, {0.01 * tick + 0.02, 0.01});  // allocation-free itself
      const IsmpcTick data = t.Tick();
      const long before = g_allocations.load();
      qp.Update(data);
      qp.SetInitialGuess(data, u, u);
      qp.problem().LowerToQp();
      qp.problem().NlpInitialPoint(sol.x.data());
      qp.ZmpVelocities(sol, data, &ux, &uy);
      if (tick > 0) during += g_allocations.load() - before;
    }
    EXPECT_EQ(during, 0) << ToString(f);
    EXPECT_NEAR(ux[0], 0.1, 1e-9) << ToString(f);  // the calls did their work
  }
}

}  // namespace
}  // namespace steplab::ismpc
