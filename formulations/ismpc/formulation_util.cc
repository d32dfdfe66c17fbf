#include "ismpc/formulation_util.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace steplab::ismpc::internal {

model::SparseMatrix FromPattern(int rows, int cols, const Triplets& t) {
  model::SparseMatrix A(rows, cols);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

int EntryIndex(const model::SparseMatrix& m, int row, int col) {
  const int* inner = m.innerIndexPtr();
  const int* begin = inner + m.outerIndexPtr()[col];
  const int* end = inner + m.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  if (it == end || *it != row) {
    throw std::logic_error("IsmpcProblem: entry (" + std::to_string(row) + ", " +
                           std::to_string(col) + ") missing from the pattern");
  }
  return static_cast<int>(it - inner);
}

int FullColumnStart(const model::SparseMatrix& m, int col, int rows) {
  const int start = m.outerIndexPtr()[col];
  for (int r = 0; r < rows; ++r) {
    if (m.outerIndexPtr()[col + 1] - start <= r || m.innerIndexPtr()[start + r] != r) {
      throw std::logic_error("IsmpcProblem: column " + std::to_string(col) + " is not full");
    }
  }
  return start;
}

void ShiftGroups(Eigen::VectorXd* v, int offset, int stride, int count, int shift, bool pad_last) {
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

void ShiftMap(std::vector<int>* map, int offset, int stride, int count, int by, int from_offset) {
  for (int g = 0; g < count; ++g)
    for (int r = 0; r < stride; ++r)
      (*map)[offset + stride * g + r] =
          g + by >= 0 && g + by < count ? from_offset + stride * (g + by) + r : -1;
}

}  // namespace steplab::ismpc::internal
