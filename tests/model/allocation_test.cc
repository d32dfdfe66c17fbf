// Value updates and re-lowering allocate nothing once the structure is built
// (the real-time contract of the layer). Every heap allocation is counted at
// the malloc level, so that Eigen's (which call malloc directly) count as
// well as operator new's; this is why the test is its own executable:
//  * normal builds replace malloc/calloc/realloc/free, forwarding to glibc's
//    __libc_* functions (glibc supports replacing malloc in the program);
//  * ASan builds, where the sanitizer owns malloc, use its allocation hooks.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <functional>

#include "hs071.h"
#include "lowering_fixture.h"
#include "model/problem.h"
#include <vector>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// From the sanitizer runtime (sanitizer/allocator_interface.h, which GCC
// does not install).
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, size_t), void (*free_hook)(const volatile void*));
namespace {
void CountMalloc(const volatile void*, size_t) { g_allocations.fetch_add(1); }
void IgnoreFree(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(CountMalloc, IgnoreFree);
}  // namespace
#else
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* p, size_t size);
void __libc_free(void* p);

void* malloc(size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
}  // extern "C"
#endif

namespace steplab::model {
namespace {

using testing::LoweringFixture;

long AllocationsIn(const std::function<void()>& f) {
  const long before = g_allocations.load();
  f();
  return g_allocations.load() - before;
}

TEST(Allocations, CounterSeesOperatorNewAndEigen) {
  volatile int size = 8;  // keeps the compiler from eliding the allocations
  EXPECT_GE(AllocationsIn([&] {
              std::vector<int> v(size);
              EXPECT_EQ(v.size(), 8u);
            }),
            1);
  EXPECT_GE(AllocationsIn([&] {
              Eigen::VectorXd v = Eigen::VectorXd::Constant(size, 1.0);
              EXPECT_EQ(v.sum(), 8.0);
            }),
            1);
}

TEST(Allocations, SecondLoweringAndValueUpdatesAllocateNothing) {
  LoweringFixture f;
  f.p.LowerToQp();  // builds the structure
  // Prepared outside the measured region: new values on the same patterns.
  SparseMatrix A1 = f.p.linear_constraint("L1").A();
  for (int k = 0; k < A1.nonZeros(); ++k) A1.valuePtr()[k] *= 2;
  const Eigen::Vector2d lo(-3, -4), up(3, 4);
  const Eigen::Vector3d q1(0.1, 0.2, 0.3);
  const Eigen::VectorXd b_lo = Eigen::VectorXd::Constant(1, -1), b_up = Eigen::VectorXd::Ones(1);
  LinearConstraint& l1 = f.p.linear_constraint("L1");
  QuadraticCost& c1 = f.p.quadratic_cost("Q1");
  const SparseMatrix P1 = c1.P();

  EXPECT_EQ(AllocationsIn([&] { f.p.LowerToQp(); }), 0);
  EXPECT_EQ(AllocationsIn([&] {
              l1.UpdateCoefficients(A1);
              l1.SetBounds(lo, up);
              l1.mutable_values()[0] = 5;
              c1.SetLinear(q1, 1.0);
              c1.UpdateHessian(P1);
              c1.mutable_hessian_values()[1] = 0.25;
              f.p.SetVariableBounds(f.b, b_lo, b_up);
              f.p.SetInitialValues(f.b, b_up);
              f.p.LowerToQp();
            }),
            0);
  EXPECT_EQ(f.p.LowerToQp().u[5], 1);  // the update did happen
  EXPECT_EQ(f.p.LowerToQp().A.coeff(0, 3), 5);
  // The other change marks: ranged values, bounds and costs marked by hand.
  EXPECT_EQ(AllocationsIn([&] {
              l1.mutable_values(1, 3)[1] = 6;  // (1, c1)
              l1.MarkValuesChanged(0, 1);
              l1.MarkBoundsChanged();
              l1.mutable_lower()[0] = -5;
              c1.MarkHessianChanged();
              c1.MarkLinearChanged();
              c1.mutable_linear()[0] = 0.5;
              c1.set_constant(2.0);
              f.p.LowerToQp();
            }),
            0);
  EXPECT_EQ(f.p.LowerToQp().A.coeff(1, 4), 6);
  EXPECT_EQ(f.p.LowerToQp().l[0], -5);
}

TEST(Allocations, NlpViewEvaluationsAllocateNothingAfterTheFirst) {
  Problem p;
  examples::hs071::AddHs071(&p);
  const int n = p.num_variables(), m = p.nlp_num_rows();
  std::vector<double> x{1.2, 4.5, 3.8, 1.4}, g(m), grad(n), lambda{0.3, -0.2};
  std::vector<double> jac(p.NlpJacobianNonZeros()), hess(p.NlpHessianNonZeros());
  std::vector<int> r(jac.size()), c(jac.size()), hr(hess.size()), hc(hess.size());
  std::vector<double> lo(n), up(n), glo(m), gup(m);
  p.NlpObjective(x.data());
  EXPECT_EQ(AllocationsIn([&] {
              p.NlpObjective(x.data());
              p.NlpGradient(x.data(), grad.data());
              p.NlpConstraints(x.data(), g.data());
              p.NlpJacobianStructure(r.data(), c.data());
              p.NlpJacobianValues(x.data(), jac.data());
              p.NlpHessianStructure(hr.data(), hc.data());
              p.NlpHessianValues(x.data(), 1.0, lambda.data(), hess.data());
              p.NlpVariableBounds(lo.data(), up.data());
              p.NlpRowBounds(glo.data(), gup.data());
            }),
            0);
}

}  // namespace
}  // namespace steplab::model
