// The three IS-MPC formulations behind IsmpcFormulation (ismpc_formulation.h):
// the factory makes the class the config names, with the blocks and rows of
// the table in ismpc_problem.h; each formulation's warm-start shift agrees
// with its own shift maps (two implementations of the same shift: the dense
// solver's factorisation follows the maps, the warm start the shift); a
// frame change moves the footsteps and ZMP samples as points, the ZMP
// velocities as vectors, leaves the offsets alone, and its inverse restores
// the solution.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "ismpc/condensed_formulation.h"
#include "ismpc/ismpc_formulation.h"
#include "ismpc/ismpc_problem.h"
#include "ismpc/offset_formulation.h"
#include "ismpc/sparse_formulation.h"
#include "seed_tick.h"

namespace steplab::ismpc {
namespace {

using testing::SeedTick;

constexpr Formulation kAll[] = {Formulation::kCondensed, Formulation::kSparse,
                                Formulation::kOffset};

// A tick of the seed walk in single support with a double support ahead.
SeedTick Tick() {
  SeedTick t(TailKind::kAnticipative, 1.0, 1.0);
  t.At(1.3, {0.1, 0.05}, {0.15, 0.02});
  return t;
}

TEST(IsmpcFormulations, TheFactoryMakesTheNamedClassWithItsBlocksAndRows) {
  const SeedTick t = Tick();
  const int C = t.C, F = t.layout.max_adaptable();
  for (const Formulation f : kAll) {
    SCOPED_TRACE(ToString(f));
    const std::unique_ptr<IsmpcFormulation> made = MakeIsmpcFormulation(t.Config(f));
    const IsmpcProblem problem(t.Config(f));
    const IsmpcFormulation* both[] = {made.get(), &problem.formulation()};
    for (const IsmpcFormulation* q : both) {
      EXPECT_EQ(q->formulation(), f);
      const IsmpcBlocks& b = q->blocks();
      const model::Problem& p = q->problem();
      EXPECT_GE(b.footstep_x, 0);
      EXPECT_GE(b.footstep_y, 0);
      switch (f) {
        case Formulation::kCondensed:
          EXPECT_NE(dynamic_cast<const CondensedFormulation*>(q), nullptr);
          EXPECT_GE(b.zmp_velocity_x, 0);
          EXPECT_LT(b.zmp_x, 0);
          EXPECT_LT(b.zmp_offset_x, 0);
          EXPECT_EQ(p.num_variables(), 2 * C + 2 * F);
          EXPECT_EQ(p.num_linear_rows(), 2 * C + 2 * F + 2);
          break;
        case Formulation::kSparse:
          EXPECT_NE(dynamic_cast<const SparseFormulation*>(q), nullptr);
          EXPECT_GE(b.zmp_velocity_x, 0);
          EXPECT_GE(b.zmp_x, 0);
          EXPECT_LT(b.zmp_offset_x, 0);
          EXPECT_EQ(p.num_variables(), 4 * C + 2 * F);
          EXPECT_EQ(p.num_linear_rows(), 4 * C + 2 * F + 2);
          break;
        case Formulation::kOffset:
          EXPECT_NE(dynamic_cast<const OffsetFormulation*>(q), nullptr);
          EXPECT_LT(b.zmp_velocity_x, 0);
          EXPECT_LT(b.zmp_x, 0);
          EXPECT_GE(b.zmp_offset_x, 0);
          EXPECT_EQ(p.num_variables(), 2 * C + 2 * F);
          EXPECT_EQ(p.num_linear_rows(), 2 * F + 2);
          break;
      }
    }
  }
}

TEST(IsmpcFormulations, TheSampleShiftAgreesWithItsShiftMaps) {
  const SeedTick t = Tick();
  const int C = t.C;
  for (const Formulation f : kAll) {
    for (const int slot_shift : {0, 1}) {
      SCOPED_TRACE(std::string(ToString(f)) + ", slot shift " + std::to_string(slot_shift));
      IsmpcProblem qp(t.Config(f));
      qp.Update(t.Tick());
      const model::Problem& p = qp.problem();
      const int rows = p.num_linear_rows(), n = p.num_variables();
      model::Solution before;
      before.x = Eigen::VectorXd::Zero(n);
      before.y_rows = Eigen::VectorXd::LinSpaced(rows, 1.0, rows);  // distinct, nonzero
      before.y_bounds = Eigen::VectorXd::LinSpaced(n, 1000.0, 1000.0 + n - 1);
      model::Solution after = before;
      ShiftSolutionBySample(qp, slot_shift, &after);
      std::vector<int> row_from, column_from;
      SampleShiftMaps(qp, slot_shift, &row_from, &column_from);
      ASSERT_EQ(static_cast<int>(row_from.size()), rows + n);
      ASSERT_EQ(static_cast<int>(column_from.size()), n);
      int moved_rows = 0, moved_columns = 0;
      for (int i = 0; i < rows; ++i) {
        if (row_from[i] >= 0) {
          EXPECT_EQ(after.y_rows[i], before.y_rows[row_from[i]]) << "row " << i;
          moved_rows += row_from[i] != i;
        } else {  // new: the last sample keeps its own, a slot past the end starts at zero
          EXPECT_TRUE(after.y_rows[i] == before.y_rows[i] || after.y_rows[i] == 0.0) << "row " << i;
        }
      }
      for (int j = 0; j < n; ++j) {
        EXPECT_EQ(row_from[rows + j], column_from[j] >= 0 ? rows + column_from[j] : -1);
        if (column_from[j] >= 0) {
          EXPECT_EQ(after.y_bounds[j], before.y_bounds[column_from[j]]) << "variable " << j;
          moved_columns += column_from[j] != j;
        } else {
          EXPECT_TRUE(after.y_bounds[j] == before.y_bounds[j] || after.y_bounds[j] == 0.0)
              << "variable " << j;
        }
      }
      // Every ZMP block shifts by one sample (C − 1 continuing entries each);
      // the footstep slots and the kinematic rows with the slot shift.
      const int F = qp.config().max_footsteps;
      const int zmp_blocks = f == Formulation::kSparse ? 4 : 2;
      const int moved_slots = slot_shift > 0 ? F - slot_shift : 0;
      EXPECT_EQ(moved_columns, zmp_blocks * (C - 1) + 2 * moved_slots);
      const int box_rows = f == Formulation::kOffset ? 0 : 2 * (C - 1);
      const int dynamics_rows = f == Formulation::kSparse ? 2 * (C - 1) : 0;
      EXPECT_EQ(moved_rows, box_rows + dynamics_rows + 2 * moved_slots);
    }
  }
}

TEST(IsmpcFormulations, AFrameChangeMovesPointsAndVectorsAndItsInverseRestores) {
  const SeedTick t = Tick();
  const int C = t.C;
  FrameChange change;
  change.cos = std::cos(0.3);
  change.sin = std::sin(0.3);
  change.offset_m = {0.2, -0.1};
  FrameChange inverse;  // p = R p' + o ⇒ p' = Rᵀ(p − o)
  inverse.cos = change.cos;
  inverse.sin = -change.sin;
  inverse.offset_m = -inverse.Vector(change.offset_m);
  for (const Formulation f : kAll) {
    SCOPED_TRACE(ToString(f));
    IsmpcProblem qp(t.Config(f));
    qp.Update(t.Tick());
    const model::Problem& p = qp.problem();
    const IsmpcBlocks& b = qp.blocks();
    const int n = p.num_variables(), rows = p.num_linear_rows();
    model::Solution before;
    before.x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    before.y_rows = Eigen::VectorXd::LinSpaced(rows, 0.5, 3.0);
    before.y_bounds = Eigen::VectorXd::LinSpaced(n, -2.0, 1.0);
    model::Solution after = before;
    ChangeSolutionFrame(qp, change, &after);
    auto pair = [&](const Eigen::VectorXd& v, model::BlockId x, model::BlockId y, int i) {
      return Eigen::Vector2d(v[p.block(x).offset + i], v[p.block(y).offset + i]);
    };
    for (int s = 0; s < qp.config().max_footsteps; ++s) {
      EXPECT_TRUE(pair(after.x, b.footstep_x, b.footstep_y, s)
                      .isApprox(change.Point(pair(before.x, b.footstep_x, b.footstep_y, s))));
    }
    for (int i = 0; i < C; ++i) {
      if (b.zmp_velocity_x >= 0) {
        EXPECT_TRUE(
            pair(after.x, b.zmp_velocity_x, b.zmp_velocity_y, i)
                .isApprox(change.Vector(pair(before.x, b.zmp_velocity_x, b.zmp_velocity_y, i))));
      }
      if (b.zmp_x >= 0) {
        EXPECT_TRUE(pair(after.x, b.zmp_x, b.zmp_y, i)
                        .isApprox(change.Point(pair(before.x, b.zmp_x, b.zmp_y, i))));
      }
      if (b.zmp_offset_x >= 0) {  // in their boxes' frames
        EXPECT_EQ(pair(after.x, b.zmp_offset_x, b.zmp_offset_y, i),
                  pair(before.x, b.zmp_offset_x, b.zmp_offset_y, i));
        EXPECT_EQ(pair(after.y_bounds, b.zmp_offset_x, b.zmp_offset_y, i),
                  pair(before.y_bounds, b.zmp_offset_x, b.zmp_offset_y, i));
      }
    }
    EXPECT_FALSE(after.y_rows.isApprox(before.y_rows));  // the stability duals rotate
    ChangeSolutionFrame(qp, inverse, &after);
    EXPECT_LT((after.x - before.x).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((after.y_rows - before.y_rows).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((after.y_bounds - before.y_bounds).cwiseAbs().maxCoeff(), 1e-12);
  }
}

}  // namespace
}  // namespace steplab::ismpc
