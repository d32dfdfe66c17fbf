#include "qp/mat_io.h"

#include <matio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "scenario/input_error.h"

namespace steplab::qp {
namespace {

using model::SparseMatrix;
using scenario::InputError;

[[noreturn]] void Fail(const std::string& path, const std::string& var, const std::string& msg) {
  throw InputError(path + ": " + var + ": " + msg);
}

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatPtr = std::unique_ptr<mat_t, MatCloser>;
using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

std::string Dims(const matvar_t* v) {
  std::ostringstream s;
  for (int k = 0; k < v->rank; ++k) s << (k ? "x" : "") << v->dims[k];
  return s.str();
}

VarPtr ReadVar(mat_t* mat, const std::string& path, const char* name, const char* expected) {
  VarPtr v(Mat_VarRead(mat, name));
  if (!v) Fail(path, name, std::string("expected ") + expected + ", got no such variable (or an unreadable one)");
  if (v->rank < 0 || (v->rank > 0 && v->dims == nullptr))
    Fail(path, name, std::string("expected ") + expected + ", got an array without dimensions");
  if (v->isComplex) Fail(path, name, std::string("expected ") + expected + ", got a complex array");
  return v;
}

// Element k of a dense numeric array of any real class, as a double.
bool DenseElement(const matvar_t* v, std::size_t k, double* out) {
  const void* d = v->data;
  switch (v->class_type) {
    case MAT_C_DOUBLE: *out = static_cast<const double*>(d)[k]; return true;
    case MAT_C_SINGLE: *out = static_cast<const float*>(d)[k]; return true;
    case MAT_C_INT8: *out = static_cast<const std::int8_t*>(d)[k]; return true;
    case MAT_C_UINT8: *out = static_cast<const std::uint8_t*>(d)[k]; return true;
    case MAT_C_INT16: *out = static_cast<const std::int16_t*>(d)[k]; return true;
    case MAT_C_UINT16: *out = static_cast<const std::uint16_t*>(d)[k]; return true;
    case MAT_C_INT32: *out = static_cast<const std::int32_t*>(d)[k]; return true;
    case MAT_C_UINT32: *out = static_cast<const std::uint32_t*>(d)[k]; return true;
    case MAT_C_INT64: *out = static_cast<double>(static_cast<const std::int64_t*>(d)[k]); return true;
    case MAT_C_UINT64: *out = static_cast<double>(static_cast<const std::uint64_t*>(d)[k]); return true;
    default: return false;
  }
}

// A dense real vector of `expected_size` entries (n×1 or 1×n; 0×0 or 0×1 when empty).
Eigen::VectorXd ReadVector(mat_t* mat, const std::string& path, const char* name,
                           long expected_size, bool allow_infinite) {
  std::ostringstream want;
  want << "a dense real vector of " << expected_size << " entries";
  VarPtr v = ReadVar(mat, path, name, want.str().c_str());
  std::size_t numel = 1;
  bool overflow = v->dims == nullptr && v->rank > 0;
  for (int k = 0; k < v->rank && !overflow; ++k) {
    if (v->dims[k] != 0 && numel > std::numeric_limits<std::size_t>::max() / v->dims[k]) overflow = true;
    numel *= v->dims[k];
  }
  if (overflow) Fail(path, name, "expected " + want.str() + ", got dimensions that overflow");
  const bool is_vector = v->rank == 2 && (v->dims[0] == 1 || v->dims[1] == 1 || numel == 0);
  double probe;
  if (v->class_type == MAT_C_SPARSE || !is_vector ||
      static_cast<long>(numel) != expected_size || (numel > 0 && !DenseElement(v.get(), 0, &probe)))
    Fail(path, name, "expected " + want.str() + ", got a " + Dims(v.get()) + " array of class " +
                         std::to_string(static_cast<int>(v->class_type)));
  if (numel > 0 && (v->data == nullptr || v->data_size <= 0 ||
                    v->nbytes / static_cast<std::size_t>(v->data_size) < numel))
    Fail(path, name, "expected " + want.str() + ", got no or too little data (truncated file?)");
  Eigen::VectorXd out(expected_size);
  for (long i = 0; i < expected_size; ++i) {
    DenseElement(v.get(), i, &out[i]);
    const bool bad = std::isnan(out[i]) || (!allow_infinite && !std::isfinite(out[i]));
    if (bad) {
      std::ostringstream s;
      s << "expected " << (allow_infinite ? "no NaN" : "finite values") << ", got " << out[i]
        << " at entry " << i;
      Fail(path, name, s.str());
    }
  }
  return out;
}

double ReadScalar(mat_t* mat, const std::string& path, const char* name) {
  VarPtr v = ReadVar(mat, path, name, "a real 1x1 scalar");
  double value = 0;
  if (v->class_type == MAT_C_SPARSE || v->rank != 2 || v->dims[0] != 1 || v->dims[1] != 1 ||
      v->data == nullptr || !DenseElement(v.get(), 0, &value))
    Fail(path, name, "expected a real 1x1 scalar, got a " + Dims(v.get()) + " array");
  if (!std::isfinite(value)) Fail(path, name, "expected a finite scalar, got " + std::to_string(value));
  return value;
}

// Far above the largest Maros–Meszaros problem (BOYD2, n + m < 1e6), far
// below what would overflow int indices or n*n.
constexpr int kMaxSize = 100000000;

int ReadSize(mat_t* mat, const std::string& path, const char* name) {
  const double v = ReadScalar(mat, path, name);
  if (v < 0 || v != std::floor(v))
    Fail(path, name, "expected a non-negative integer, got " + std::to_string(v));
  if (v > kMaxSize)
    Fail(path, name, "expected a size of at most " + std::to_string(kMaxSize) + ", got " +
                         std::to_string(v));
  return static_cast<int>(v);
}

SparseMatrix ReadSparse(mat_t* mat, const std::string& path, const char* name, long rows, long cols) {
  std::ostringstream want;
  want << "a " << rows << "x" << cols << " sparse real matrix";
  VarPtr v = ReadVar(mat, path, name, want.str().c_str());
  if (v->class_type != MAT_C_SPARSE || v->rank != 2 || static_cast<long>(v->dims[0]) != rows ||
      static_cast<long>(v->dims[1]) != cols)
    Fail(path, name, "expected " + want.str() + ", got a " + Dims(v.get()) + " array of class " +
                         std::to_string(static_cast<int>(v->class_type)));
  const auto* sp = static_cast<const mat_sparse_t*>(v->data);
  if (sp == nullptr) Fail(path, name, "expected " + want.str() + ", got no data (truncated file?)");
  // Validate the whole compressed-column structure before touching any entry:
  // matio passes corrupt column pointers and null arrays through unchanged.
  if (sp->jc == nullptr || static_cast<long>(sp->njc) != cols + 1)
    Fail(path, name, "expected " + std::to_string(cols + 1) + " column pointers, got " +
                         std::to_string(sp->jc == nullptr ? 0 : sp->njc));
  if (sp->jc[0] != 0)
    Fail(path, name, "expected column pointer 0 to be 0, got " + std::to_string(sp->jc[0]));
  for (long j = 0; j < cols; ++j)
    if (sp->jc[j] > sp->jc[j + 1])
      Fail(path, name, "expected non-decreasing column pointers, got jc(" + std::to_string(j) +
                           ") = " + std::to_string(sp->jc[j]) + " > jc(" + std::to_string(j + 1) +
                           ") = " + std::to_string(sp->jc[j + 1]));
  const mat_uint32_t nnz = sp->jc[cols];
  if (nnz > sp->nzmax || nnz > sp->nir || nnz > sp->ndata ||
      nnz > static_cast<mat_uint32_t>(std::numeric_limits<int>::max()))
    Fail(path, name, "expected " + std::to_string(nnz) + " stored entries (jc(end)), got nzmax " +
                         std::to_string(sp->nzmax) + ", " + std::to_string(sp->nir) +
                         " row indices and " + std::to_string(sp->ndata) +
                         " values (truncated or corrupt file?)");
  if (nnz > 0 && sp->ir == nullptr)
    Fail(path, name, "expected " + std::to_string(nnz) + " row indices, got none (truncated file?)");
  if (nnz > 0 && sp->data == nullptr)
    Fail(path, name, "expected " + std::to_string(nnz) + " values, got none (truncated file?)");
  if (nnz > 0 && v->data_type != MAT_T_DOUBLE)
    Fail(path, name, "expected double values, got data type " +
                         std::to_string(static_cast<int>(v->data_type)));
  for (mat_uint32_t k = 0; k < nnz; ++k)
    if (static_cast<long>(sp->ir[k]) >= rows)
      Fail(path, name, "expected row indices below " + std::to_string(rows) + ", got " +
                           std::to_string(sp->ir[k]) + " at entry " + std::to_string(k));
  const auto* values = static_cast<const double*>(sp->data);
  std::vector<Eigen::Triplet<double, int>> triplets;
  triplets.reserve(nnz);
  for (long j = 0; j < cols; ++j) {
    for (mat_uint32_t k = sp->jc[j]; k < sp->jc[j + 1]; ++k) {
      if (!std::isfinite(values[k])) {
        std::ostringstream s;
        s << "expected finite values, got " << values[k] << " at (" << sp->ir[k] << "," << j << ")";
        Fail(path, name, s.str());
      }
      triplets.emplace_back(static_cast<int>(sp->ir[k]), static_cast<int>(j), values[k]);
    }
  }
  SparseMatrix M(rows, cols);
  M.setFromTriplets(triplets.begin(), triplets.end());
  M.makeCompressed();
  return M;
}

// The upper triangle of a symmetric P stored full (or as one triangle).
SparseMatrix UpperTriangle(const SparseMatrix& P_full, const std::string& path) {
  const SparseMatrix upper = P_full.triangularView<Eigen::Upper>();
  const SparseMatrix lower = P_full.triangularView<Eigen::StrictlyLower>();
  if (lower.nonZeros() == 0) return upper;
  const SparseMatrix strict_upper = P_full.triangularView<Eigen::StrictlyUpper>();
  const SparseMatrix lower_t = lower.transpose();
  if (strict_upper.nonZeros() == 0) {  // only the lower triangle stored
    SparseMatrix out = lower_t;
    out += SparseMatrix(P_full.triangularView<Eigen::Upper>());
    return out;
  }
  const double scale = std::max(1.0, P_full.coeffs().cwiseAbs().maxCoeff());
  const double asym = SparseMatrix(strict_upper - lower_t).coeffs().cwiseAbs().maxCoeff();
  if (asym > 1e-12 * scale) {
    std::ostringstream s;
    s << "expected a symmetric matrix, got max |P - P'| = " << asym;
    Fail(path, "P", s.str());
  }
  return upper;
}

}  // namespace

model::QpData ReadQpMat(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(path + ": expected a MAT file, got no such file");
  MatPtr mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw InputError(path + ": expected a MATLAB 5/7.3 MAT file, got an unreadable file");
  model::QpData qp;
  const int n = ReadSize(mat.get(), path, "n");
  const int m = ReadSize(mat.get(), path, "m");
  if (n < 1) Fail(path, "n", "expected n >= 1, got 0");
  qp.P = UpperTriangle(ReadSparse(mat.get(), path, "P", n, n), path);
  qp.q = ReadVector(mat.get(), path, "q", n, false);
  qp.r = ReadScalar(mat.get(), path, "r");
  qp.A = ReadSparse(mat.get(), path, "A", m, n);
  qp.l = ReadVector(mat.get(), path, "l", m, true);
  qp.u = ReadVector(mat.get(), path, "u", m, true);
  for (int i = 0; i < m; ++i)
    if (qp.l[i] > qp.u[i]) {
      std::ostringstream s;
      s << "expected l <= u, got l(" << i << ") = " << qp.l[i] << " > u(" << i << ") = " << qp.u[i];
      Fail(path, "l", s.str());
    }
  return qp;
}

namespace {

void WriteVar(mat_t* mat, matvar_t* var, const std::string& path, const char* name) {
  if (var == nullptr) Fail(path, name, "expected to create the variable, got a matio error");
  const int rc = Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE);
  Mat_VarFree(var);
  if (rc != 0) Fail(path, name, "expected to write the variable, got a matio error");
}

void WriteDense(mat_t* mat, const std::string& path, const char* name, const Eigen::VectorXd& v) {
  std::vector<double> data(v.data(), v.data() + v.size());
  for (double& d : data)
    if (model::IsInfiniteBound(d)) d = d > 0 ? model::kInfinity : -model::kInfinity;
  std::size_t dims[2] = {static_cast<std::size_t>(v.size()), 1};
  WriteVar(mat, Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), MAT_F_DONT_COPY_DATA),
           path, name);
}

void WriteScalar(mat_t* mat, const std::string& path, const char* name, double value) {
  Eigen::VectorXd v(1);
  v[0] = value;
  WriteDense(mat, path, name, v);
}

void WriteSparse(mat_t* mat, const std::string& path, const char* name, const SparseMatrix& M_in) {
  SparseMatrix M = M_in;
  M.makeCompressed();
  std::vector<mat_uint32_t> ir(M.innerIndexPtr(), M.innerIndexPtr() + M.nonZeros());
  std::vector<mat_uint32_t> jc(M.outerIndexPtr(), M.outerIndexPtr() + M.cols() + 1);
  std::vector<double> data(M.valuePtr(), M.valuePtr() + M.nonZeros());
  mat_sparse_t sp{};
  sp.nzmax = static_cast<mat_uint32_t>(data.size());
  sp.ir = ir.data();
  sp.nir = static_cast<mat_uint32_t>(ir.size());
  sp.jc = jc.data();
  sp.njc = static_cast<mat_uint32_t>(jc.size());
  sp.ndata = static_cast<mat_uint32_t>(data.size());
  sp.data = data.data();
  std::size_t dims[2] = {static_cast<std::size_t>(M.rows()), static_cast<std::size_t>(M.cols())};
  WriteVar(mat, Mat_VarCreate(name, MAT_C_SPARSE, MAT_T_DOUBLE, 2, dims, &sp, MAT_F_DONT_COPY_DATA),
           path, name);
}

}  // namespace

void WriteQpMat(const std::string& path, const model::QpData& qp) {
  model::ValidateQpData(qp, path);
  MatPtr mat(Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5));
  if (!mat) throw InputError(path + ": expected a writable file, got an error creating it");
  const SparseMatrix strict = qp.P.triangularView<Eigen::StrictlyUpper>();
  SparseMatrix P_full = SparseMatrix(qp.P.triangularView<Eigen::Upper>()) + SparseMatrix(strict.transpose());
  WriteScalar(mat.get(), path, "n", qp.n());
  WriteScalar(mat.get(), path, "m", qp.m());
  WriteSparse(mat.get(), path, "P", P_full);
  WriteDense(mat.get(), path, "q", qp.q);
  WriteScalar(mat.get(), path, "r", qp.r);
  WriteSparse(mat.get(), path, "A", qp.A);
  WriteDense(mat.get(), path, "l", qp.l);
  WriteDense(mat.get(), path, "u", qp.u);
}

std::string QpNameFromPath(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

std::vector<std::string> ListQpFiles(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::is_regular_file(path)) return {path};
  if (!fs::is_directory(path)) throw InputError(path + ": expected a .mat file or a directory, got neither");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(path))
    if (e.is_regular_file() && e.path().extension() == ".mat") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(path + ": expected a directory with .mat files, got none");
  return files;
}

}  // namespace steplab::qp
