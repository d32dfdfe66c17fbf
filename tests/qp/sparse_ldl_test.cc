// SparseLdl with the ordering of the entries expected to be nonzero
// (Analyze's likely_nonzero) and the per-matrix trees of AnalyzeNonzeros
// and FactorSignedNonzeros: every matrix of the pattern still factorises
// exactly, whichever entries are nonzero, in any order of the calls, and
// the factor of the likely nonzeros has their own fill. The pivot counts
// of FactorSigned tell a wrong sign (inertia) from a tiny pivot.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <random>
#include <vector>

#include "qp/sparse_ldl.h"

namespace steplab::qp {
namespace {

// The full upper triangle of an N×N matrix as a CSC pattern.
struct DensePattern {
  explicit DensePattern(int N) : N(N), ptr(N + 1, 0) {
    for (int j = 0; j < N; ++j) {
      for (int i = 0; i <= j; ++i) idx.push_back(i);
      ptr[j + 1] = static_cast<int>(idx.size());
    }
  }
  int N;
  std::vector<int> ptr, idx;
};

// Values over `pat` of the symmetric matrix K (upper triangle).
std::vector<double> Values(const DensePattern& pat, const Eigen::MatrixXd& K) {
  std::vector<double> v;
  for (int j = 0; j < pat.N; ++j)
    for (int k = pat.ptr[j]; k < pat.ptr[j + 1]; ++k) v.push_back(K(pat.idx[k], j));
  return v;
}

// ‖K x − b‖∞ for x from the factorisation.
double SolveResidual(SparseLdl* ldl, const Eigen::MatrixXd& K, const Eigen::VectorXd& b) {
  Eigen::VectorXd x = b;
  ldl->Solve(x.data());
  return (K * x - b).lpNorm<Eigen::Infinity>();
}

// A path graph (tridiagonal after a random permutation), positive definite.
Eigen::MatrixXd PermutedPath(int N, std::mt19937* rng) {
  std::vector<int> order(N);
  for (int i = 0; i < N; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), *rng);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(N, N);
  for (int t = 0; t < N; ++t) K(order[t], order[t]) = 4.0;
  for (int t = 0; t + 1 < N; ++t) K(order[t], order[t + 1]) = K(order[t + 1], order[t]) = -1.0;
  return K;
}

TEST(SparseLdl, OrderingOfTheLikelyNonzerosHasTheirFill) {
  constexpr int N = 40;
  std::mt19937 rng(3);
  const DensePattern pat(N);
  const Eigen::MatrixXd K = PermutedPath(N, &rng);
  const std::vector<double> v = Values(pat, K);
  std::vector<unsigned char> likely(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) likely[k] = v[k] != 0.0;
  const std::vector<signed char> sign(N, 1);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(N, -1.0, 2.0);

  SparseLdl plain, masked;
  plain.Analyze(N, pat.ptr, pat.idx);
  masked.Analyze(N, pat.ptr, pat.idx, &likely);
  for (SparseLdl* ldl : {&plain, &masked}) {
    ldl->AnalyzeNonzeros(v.data());
    ASSERT_EQ(ldl->FactorSigned(v.data(), sign.data(), 1e-13, 1e-7), 0);
    EXPECT_LE(SolveResidual(ldl, K, b), 1e-12);
  }
  // A path ordered as a path has no fill: N − 1 entries in L.
  EXPECT_EQ(masked.factor_entries(), N - 1);
  EXPECT_GT(plain.factor_entries(), N - 1);
}

TEST(SparseLdl, EveryMatrixOfThePatternFactorisesAfterAMaskedAnalyze) {
  constexpr int N = 30;
  std::mt19937 rng(7);
  const DensePattern pat(N);
  const Eigen::MatrixXd sparse = PermutedPath(N, &rng);
  std::vector<unsigned char> likely(pat.idx.size());
  {
    const std::vector<double> v = Values(pat, sparse);
    for (std::size_t k = 0; k < v.size(); ++k) likely[k] = v[k] != 0.0;
  }
  // Quasi-definite, every entry nonzero: [H Bᵀ; B −D] with H, D definite.
  constexpr int nx = 18;
  std::normal_distribution<double> normal;
  Eigen::MatrixXd R(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) R(i, j) = normal(rng);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(N, N);
  dense.topLeftCorner(nx, nx) = R.topLeftCorner(nx, nx) * R.topLeftCorner(nx, nx).transpose() +
                                Eigen::MatrixXd::Identity(nx, nx);
  const int ny = N - nx;
  dense.bottomRightCorner(ny, ny) = -(R.bottomRightCorner(ny, ny) *
                                          R.bottomRightCorner(ny, ny).transpose() +
                                      Eigen::MatrixXd::Identity(ny, ny));
  dense.bottomLeftCorner(ny, nx) = R.bottomLeftCorner(ny, nx);
  dense.topRightCorner(nx, ny) = R.bottomLeftCorner(ny, nx).transpose();
  std::vector<signed char> sign(N, 1);
  for (int j = nx; j < N; ++j) sign[j] = -1;
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(N, 1.0, -3.0);

  SparseLdl ldl;
  ldl.Analyze(N, pat.ptr, pat.idx, &likely);
  const std::vector<double> vs = Values(pat, sparse), vd = Values(pat, dense);
  const std::vector<signed char> plus(N, 1);
  // The likely nonzeros, then every entry nonzero (new trees), then the
  // unsigned factorisation of the whole pattern, then the likely ones again.
  ldl.AnalyzeNonzeros(vs.data());
  ASSERT_EQ(ldl.FactorSigned(vs.data(), plus.data(), 1e-13, 1e-7), 0);
  EXPECT_LE(SolveResidual(&ldl, sparse, b), 1e-12);
  ldl.AnalyzeNonzeros(vd.data());
  ASSERT_EQ(ldl.FactorSigned(vd.data(), sign.data(), 1e-13, 1e-7), 0);
  EXPECT_LE(SolveResidual(&ldl, dense, b), 1e-9 * dense.lpNorm<Eigen::Infinity>());
  ASSERT_TRUE(ldl.Factor(vd.data()));
  EXPECT_LE(SolveResidual(&ldl, dense, b), 1e-9 * dense.lpNorm<Eigen::Infinity>());
  for (int j = 0; j < N; ++j) EXPECT_EQ(ldl.Pivot(j) > 0, j < nx) << j;
  ldl.AnalyzeNonzeros(vs.data());
  ASSERT_EQ(ldl.FactorSigned(vs.data(), plus.data(), 1e-13, 1e-7), 0);
  EXPECT_LE(SolveResidual(&ldl, sparse, b), 1e-12);
}

// FactorSignedNonzeros (tree grown during the factorisation) against
// AnalyzeNonzeros + FactorSigned, interleaved with the other calls, on
// masked copies of a quasi-definite matrix (rows and columns cut to the
// diagonal, as the active-set solver masks its KKT system).
TEST(SparseLdl, FactorSignedNonzerosMatchesAnalyzeThenFactor) {
  constexpr int N = 24, nx = 16;
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> pick(0, N - 1);
  Eigen::MatrixXd R(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) R(i, j) = std::abs(normal(rng)) < 0.7 ? 0.0 : normal(rng);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(N, N);
  K.topLeftCorner(nx, nx) = R.topLeftCorner(nx, nx) * R.topLeftCorner(nx, nx).transpose() +
                            Eigen::MatrixXd::Identity(nx, nx);
  K.bottomRightCorner(N - nx, N - nx) = -Eigen::MatrixXd::Identity(N - nx, N - nx);
  K.bottomLeftCorner(N - nx, nx) = R.bottomLeftCorner(N - nx, nx);
  K.topRightCorner(nx, N - nx) = R.bottomLeftCorner(N - nx, nx).transpose();
  std::vector<signed char> sign(N, 1);
  for (int j = nx; j < N; ++j) sign[j] = -1;
  const DensePattern pat(N);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(N, 2.0, -1.0);
  SparseLdl fused, split;
  fused.Analyze(N, pat.ptr, pat.idx);
  split.Analyze(N, pat.ptr, pat.idx);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd M = K;
    for (int cut = 0; cut < 6; ++cut) {
      const int j = pick(rng);
      const double d = M(j, j) > 0 ? 1.0 : -1.0;
      M.row(j).setZero();
      M.col(j).setZero();
      M(j, j) = d;
    }
    const std::vector<double> v = Values(pat, M);
    if (trial % 5 == 4) {  // the other calls in between keep both right
      const std::vector<double> full = Values(pat, K);
      ASSERT_TRUE(fused.Factor(full.data()));
      EXPECT_LE(SolveResidual(&fused, K, b), 1e-10);
      ASSERT_EQ(fused.FactorSigned(full.data(), sign.data(), 1e-13, 1e-7), 0);
      EXPECT_LE(SolveResidual(&fused, K, b), 1e-10);
    }
    ASSERT_EQ(fused.FactorSignedNonzeros(v.data(), sign.data(), 1e-13, 1e-7), 0) << trial;
    split.AnalyzeNonzeros(v.data());
    ASSERT_EQ(split.FactorSigned(v.data(), sign.data(), 1e-13, 1e-7), 0) << trial;
    EXPECT_EQ(fused.factor_entries(), split.factor_entries()) << trial;
    for (int j = 0; j < N; ++j) EXPECT_EQ(fused.Pivot(j), split.Pivot(j)) << trial << " " << j;
    EXPECT_LE(SolveResidual(&fused, M, b), 1e-10) << trial;
  }
}

// A pivot of the wrong sign is counted as such only beyond roundoff: an
// indefinite block (inertia) versus a semidefinite one (a tiny pivot).
TEST(SparseLdl, WrongSignPivotsAreTheInertiaNotTinyPivots) {
  const DensePattern pat(3);
  const std::vector<signed char> sign = {1, 1, -1};
  auto counts = [&](const Eigen::Matrix3d& K, int* replaced_plus, int* wrong_plus,
                    int* replaced_minus) {
    SparseLdl ldl;
    ldl.Analyze(3, pat.ptr, pat.idx);
    const std::vector<double> v = Values(pat, K);
    ASSERT_GE(ldl.FactorSignedNonzeros(v.data(), sign.data(), 1e-12, 1e-8), 0);
    *replaced_plus = ldl.replaced_pivots(+1);
    *wrong_plus = ldl.wrong_sign_pivots(+1);
    *replaced_minus = ldl.replaced_pivots(-1);
    EXPECT_EQ(ldl.wrong_sign_pivots(-1), 0);
  };
  int rp = 0, wp = 0, rm = 0;
  Eigen::Matrix3d K;
  K << 1, 2, 0, 2, 1, 0, 0, 0, -1;  // H = [1 2; 2 1]: eigenvalue −1
  counts(K, &rp, &wp, &rm);
  EXPECT_EQ(wp, 1);
  EXPECT_EQ(rp, 1);
  K << 1, 1, 0, 1, 1, 0, 0, 0, -1;  // H = [1 1; 1 1]: semidefinite, a zero pivot
  counts(K, &rp, &wp, &rm);
  EXPECT_EQ(rp, 1);
  EXPECT_EQ(wp, 0);
  K << 1, 0, 1, 0, 1, 1, 1, 1, -1;  // quasi-definite: no replacement
  counts(K, &rp, &wp, &rm);
  EXPECT_EQ(rp + rm + wp, 0);
}

}  // namespace
}  // namespace steplab::qp
