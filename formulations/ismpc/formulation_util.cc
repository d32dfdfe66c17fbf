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

}  // namespace steplab::ismpc::internal
