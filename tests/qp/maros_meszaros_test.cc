// Maros–Meszaros problems: the copies in tests/data (always), or the full set
// in $STEPLAB_MAROS_MESZAROS_DIR. Counts problems solved to the qpbenchmark
// "mid accuracy" (primal, dual residual and gap ≤ 1e-6, absolute, measured by
// model::ComputeQpResiduals). kMin* may only go up.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "model/qp_data.h"
#include "qp/dense_active_set_solver.h"
#include "qp/mat_io.h"
#include "qp/primal_dual_active_set_solver.h"
#include "qp/sparse_ipm_solver.h"

namespace steplab::qp {
namespace {

// Of the 28 files in tests/data/maros_meszaros.
constexpr int kMinSolvedSparse = 28;
constexpr int kMinSolvedDense = 23;  // DUALC2, PRIMALC2, QADLITTL, QSCAGR7, QSHARE2B fail
// pdas (with its interior-point fallback, which most of these LPs and
// degenerate QPs end in); pdas_alone counts those solved without it.
constexpr int kMinSolvedPdas = 28;
constexpr int kMinSolvedPdasAlone = 20;  // HS118, QADLITTL, QAFIRO, QPCBLEND, QRECIPE, QSC205,
                                         // QSCAGR7, QSHARE2B need the fallback

bool MidAccuracy(const model::QpData& qp, const QpResult& r) {
  if (!model::IsSuccess(r.status)) return false;
  const model::QpResiduals res = model::ComputeQpResiduals(qp, r.x, r.y);
  return res.primal <= 1e-6 && res.dual <= 1e-6 && res.gap <= 1e-6;
}

std::string Directory() {
  if (const char* dir = std::getenv("STEPLAB_MAROS_MESZAROS_DIR")) return dir;
  return std::string(STEPLAB_SOURCE_DIR) + "/tests/data/maros_meszaros";
}

TEST(MarosMeszaros, SmallProblemsSolvedToMidAccuracy) {
  int sparse_ok = 0, dense_ok = 0, pdas_ok = 0, pdas_alone = 0, total = 0;
  for (const std::string& file : ListQpFiles(Directory())) {
    const model::QpData qp = ReadQpMat(file);
    ++total;
    SparseIpmSettings ss;
    ss.time_limit_s = 60;
    SparseIpmSolver sparse(ss);
    sparse.Setup(qp);
    QpResult rs;
    sparse.Solve(qp, &rs);
    const bool s_ok = MidAccuracy(qp, rs);
    sparse_ok += s_ok;
    bool d_ok = false;
    if (qp.n() <= 1000) {
      DenseActiveSetSettings ds;
      ds.time_limit_s = 60;
      DenseActiveSetSolver dense(ds);
      dense.Setup(qp);
      QpResult rd;
      dense.Solve(qp, &rd);
      d_ok = MidAccuracy(qp, rd);
      dense_ok += d_ok;
      if (s_ok && d_ok) {
        EXPECT_NEAR(rs.objective, rd.objective, 1e-5 * std::max(1.0, std::abs(rs.objective)))
            << QpNameFromPath(file);
      }
    }
    PdasSettings ps;
    ps.time_limit_s = 60;
    PrimalDualActiveSetSolver pdas(ps);
    pdas.Setup(qp);
    QpResult rp;
    pdas.Solve(qp, &rp);
    const bool p_ok = MidAccuracy(qp, rp);
    pdas_ok += p_ok;
    pdas_alone += p_ok && !pdas.fell_back();
    if (s_ok && p_ok) {
      EXPECT_NEAR(rs.objective, rp.objective, 1e-5 * std::max(1.0, std::abs(rs.objective)))
          << QpNameFromPath(file);
    }
    std::printf("%-10s sparse %-18s dense %-3s pdas %s%s\n", QpNameFromPath(file).c_str(),
                s_ok ? "ok" : model::ToString(rs.status), d_ok ? "ok" : "-",
                p_ok ? "ok" : model::ToString(rp.status), pdas.fell_back() ? " (fallback)" : "");
  }
  std::printf("solved: sparse %d / %d, dense %d / %d, pdas %d / %d (%d without the fallback)\n",
              sparse_ok, total, dense_ok, total, pdas_ok, total, pdas_alone);
  if (!std::getenv("STEPLAB_MAROS_MESZAROS_DIR")) {
    EXPECT_GE(sparse_ok, kMinSolvedSparse);
    EXPECT_GE(dense_ok, kMinSolvedDense);
    EXPECT_GE(pdas_ok, kMinSolvedPdas);
    EXPECT_GE(pdas_alone, kMinSolvedPdasAlone);
  }
}

}  // namespace
}  // namespace steplab::qp
