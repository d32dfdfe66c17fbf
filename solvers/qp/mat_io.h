// Reading and writing QPs in the Maros–Meszaros MAT layout (MATLAB 5 files,
// as published by the qpbenchmark / osqp_benchmarks projects):
//
//   n, m  1×1 sizes          P  n×n sparse, full symmetric (both triangles)
//   q     n×1 dense          r  1×1 objective constant
//   A     m×n sparse         l, u  m×1 dense, ±1e20 for ±infinity
//
// for  min ½xᵀPx + qᵀx + r  s.t.  l ≤ Ax ≤ u. In memory P is kept as its
// upper triangle (model::QpData). The files of the set have the variable
// bounds as the last n rows of A (the identity); nothing here relies on it.
#ifndef STEPLAB_QP_MAT_IO_H_
#define STEPLAB_QP_MAT_IO_H_

#include <stdexcept>
#include <string>
#include <vector>

#include "model/qp_data.h"

namespace steplab::qp {

// A MAT file that cannot be read or written: the message is
// "<path>: <variable>: expected ..., got ...". The QP library's own error
// type (the command line maps it to exit status 2, like a bad scenario).
class MatFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads `path`, a MATLAB 5 MAT file (7.3/HDF5 and version 4 are rejected).
// Before matio reads anything, the file's structure is checked against its
// own declared sizes (dimensions, element sizes, inflated sizes, at most
// 256 MiB inflated; mat_io.cc, docs/robustness.md), so a corrupt file fails
// fast instead of making matio allocate what it claims. Throws
// MatFileError "<path>: <variable>: expected ..., got ..." for a
// missing, truncated or corrupt file, a missing variable, a wrong type or
// size, NaN, a non-symmetric P or l > u.
model::QpData ReadQpMat(const std::string& path);

// Writes `qp` (P given as its upper triangle) in the same layout, P stored
// full symmetric, infinite bounds as ±1e20, uncompressed. Throws
// MatFileError if the file cannot be written (leaving no file behind:
// it is written as "<path>.partial" and renamed), std::invalid_argument if
// `qp` is inconsistent.
void WriteQpMat(const std::string& path, const model::QpData& qp);

// The problem name of a MAT file: its file name without directory and ".mat".
std::string QpNameFromPath(const std::string& path);

// `path` itself if it is a file, else the sorted *.mat files of the directory.
// Throws MatFileError if it is neither or the directory has none.
std::vector<std::string> ListQpFiles(const std::string& path);

}  // namespace steplab::qp

#endif  // STEPLAB_QP_MAT_IO_H_
