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
#include "qp/sparse_ipm_solver.h"

namespace steplab::qp {
namespace {

// Of the 28 files in tests/data/maros_meszaros.
constexpr int kMinSolvedSparse = 28;
constexpr int kMinSolvedDense = 23;  // DUALC2, PRIMALC2, QADLITTL, QSCAGR7, QSHARE2B fail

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
  int sparse_ok = 0, dense_ok = 0, total = 0;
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
    std::printf("%-10s sparse %-18s dense %s\n", QpNameFromPath(file).c_str(),
                s_ok ? "ok" : model::ToString(rs.status), d_ok ? "ok" : "-");
  }
  std::printf("solved: sparse %d / %d, dense %d / %d\n", sparse_ok, total, dense_ok, total);
  if (!std::getenv("STEPLAB_MAROS_MESZAROS_DIR")) {
    EXPECT_GE(sparse_ok, kMinSolvedSparse);
    EXPECT_GE(dense_ok, kMinSolvedDense);
  }
}

}  // namespace
}  // namespace steplab::qp
