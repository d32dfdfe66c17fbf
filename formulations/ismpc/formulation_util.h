// Small helpers the IS-MPC formulations share (ismpc_formulation.h):
// building a sparsity pattern once, finding entries in a term's CSC value
// array at set-up, and shifting / rotating groups of a solution's entries
// for the warm start. Internal to formulations/ismpc.
#ifndef STEPLAB_ISMPC_FORMULATION_UTIL_H_
#define STEPLAB_ISMPC_FORMULATION_UTIL_H_

#include <Eigen/Dense>
#include <vector>

#include "model/linear_constraint.h"
#include "model/qp_data.h"

namespace steplab::ismpc::internal {

using Triplets = std::vector<Eigen::Triplet<double, int>>;

// The owner named when a user reaches for one of the formulation's terms.
inline constexpr const char* kOwner = "the IS-MPC formulation (IsmpcProblem)";

// A compressed rows × cols matrix with the entries t (set-up only).
model::SparseMatrix FromPattern(int rows, int cols, const Triplets& t);

// Writes value(row, col) into every structural entry of `pattern`, in CSC
// order, to `values` (the term's own value array).
template <typename F>
void WriteCsc(const model::SparseMatrix& pattern, double* values, F value) {
  int p = 0;
  for (int col = 0; col < pattern.outerSize(); ++col) {
    for (model::SparseMatrix::InnerIterator it(pattern, col); it; ++it) {
      values[p++] = value(it.row(), col);
    }
  }
}
template <typename F>
void WriteValues(model::LinearConstraint& term, F value) {
  WriteCsc(term.A(), term.mutable_values(), value);
}

// Position of entry (row, col) in the CSC value array of m (set-up only).
// Throws std::logic_error if the pattern lacks it.
int EntryIndex(const model::SparseMatrix& m, int row, int col);

// Start of column col in m's value array, checked to hold rows 0..rows−1
// first (a column every sample's rows enter). Throws std::logic_error.
int FullColumnStart(const model::SparseMatrix& m, int col, int rows);

// (R(θ)ᵀ)_{ab}, axes a, b ∈ {0 (x), 1 (y)}, with c = cos θ, s = sin θ.
inline double RotT(double c, double s, int a, int b) {
  if (a == b) return c;
  return a == 0 ? s : -s;
}

// v[offset + stride·i + r] ← v[offset + stride·(i + shift) + r] for
// i = 0..count−1 (r < stride); past the end: the last group (pad_last) or
// zero. Nothing for shift ≤ 0. Inline: the callers' constant stride and
// pad_last make it a plain copy loop (it runs every tick).
inline void ShiftGroups(Eigen::VectorXd* v, int offset, int stride, int count, int shift,
                        bool pad_last) {
  if (shift <= 0 || count <= 0) return;
  double* d = v->data() + offset;
  for (int i = 0; i < count; ++i) {
    const int src = i + shift;
    for (int r = 0; r < stride; ++r) {
      if (src < count)
        d[stride * i + r] = d[stride * src + r];
      else
        d[stride * i + r] = pad_last ? d[stride * (count - 1) + r] : 0.0;
    }
  }
}

// The same shift as an index map: entry offset + stride·g + r continues
// from_offset + stride·(g + by) + r, or −1 (new) past either end.
inline void ShiftMap(std::vector<int>* map, int offset, int stride, int count, int by,
                     int from_offset) {
  for (int g = 0; g < count; ++g)
    for (int r = 0; r < stride; ++r)
      (*map)[offset + stride * g + r] =
          g + by >= 0 && g + by < count ? from_offset + stride * (g + by) + r : -1;
}

// Pairs (v[x0 + i], v[y0 + i]), i < count, mapped by f (a 2-vector map).
template <typename F>
void MapPairs(Eigen::VectorXd* v, int x0, int y0, int count, F f) {
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d p = f(Eigen::Vector2d((*v)[x0 + i], (*v)[y0 + i]));
    (*v)[x0 + i] = p.x();
    (*v)[y0 + i] = p.y();
  }
}

}  // namespace steplab::ismpc::internal

#endif  // STEPLAB_ISMPC_FORMULATION_UTIL_H_
