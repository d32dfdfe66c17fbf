#include "qp/mat_io.h"

#include <matio.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>


namespace steplab::qp {
namespace {

using model::SparseMatrix;

[[noreturn]] void Fail(const std::string& path, const std::string& var, const std::string& msg) {
  throw MatFileError(path + ": " + var + ": " + msg);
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
  if (!v)
    Fail(path, name,
         std::string("expected ") + expected + ", got no such variable (or an unreadable one)");
  if (v->rank < 0 || (v->rank > 0 && v->dims == nullptr))
    Fail(path, name, std::string("expected ") + expected + ", got an array without dimensions");
  if (v->isComplex) Fail(path, name, std::string("expected ") + expected + ", got a complex array");
  return v;
}

// Element k of a dense numeric array of any real class, as a double.
bool DenseElement(const matvar_t* v, std::size_t k, double* out) {
  const void* d = v->data;
  switch (v->class_type) {
    case MAT_C_DOUBLE:
      *out = static_cast<const double*>(d)[k];
      return true;
    case MAT_C_SINGLE:
      *out = static_cast<const float*>(d)[k];
      return true;
    case MAT_C_INT8:
      *out = static_cast<const std::int8_t*>(d)[k];
      return true;
    case MAT_C_UINT8:
      *out = static_cast<const std::uint8_t*>(d)[k];
      return true;
    case MAT_C_INT16:
      *out = static_cast<const std::int16_t*>(d)[k];
      return true;
    case MAT_C_UINT16:
      *out = static_cast<const std::uint16_t*>(d)[k];
      return true;
    case MAT_C_INT32:
      *out = static_cast<const std::int32_t*>(d)[k];
      return true;
    case MAT_C_UINT32:
      *out = static_cast<const std::uint32_t*>(d)[k];
      return true;
    case MAT_C_INT64:
      *out = static_cast<double>(static_cast<const std::int64_t*>(d)[k]);
      return true;
    case MAT_C_UINT64:
      *out = static_cast<double>(static_cast<const std::uint64_t*>(d)[k]);
      return true;
    default:
      return false;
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
    if (v->dims[k] != 0 && numel > std::numeric_limits<std::size_t>::max() / v->dims[k])
      overflow = true;
    numel *= v->dims[k];
  }
  if (overflow) Fail(path, name, "expected " + want.str() + ", got dimensions that overflow");
  const bool is_vector = v->rank == 2 && (v->dims[0] == 1 || v->dims[1] == 1 || numel == 0);
  double probe;
  if (v->class_type == MAT_C_SPARSE || !is_vector || static_cast<long>(numel) != expected_size ||
      (numel > 0 && !DenseElement(v.get(), 0, &probe)))
    Fail(path, name,
         "expected " + want.str() + ", got a " + Dims(v.get()) + " array of class " +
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
  if (!std::isfinite(value))
    Fail(path, name, "expected a finite scalar, got " + std::to_string(value));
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
    Fail(path, name,
         "expected a size of at most " + std::to_string(kMaxSize) + ", got " + std::to_string(v));
  return static_cast<int>(v);
}

SparseMatrix ReadSparse(mat_t* mat, const std::string& path, const char* name, long rows,
                        long cols) {
  std::ostringstream want;
  want << "a " << rows << "x" << cols << " sparse real matrix";
  VarPtr v = ReadVar(mat, path, name, want.str().c_str());
  if (v->class_type != MAT_C_SPARSE || v->rank != 2 || static_cast<long>(v->dims[0]) != rows ||
      static_cast<long>(v->dims[1]) != cols)
    Fail(path, name,
         "expected " + want.str() + ", got a " + Dims(v.get()) + " array of class " +
             std::to_string(static_cast<int>(v->class_type)));
  const auto* sp = static_cast<const mat_sparse_t*>(v->data);
  if (sp == nullptr) Fail(path, name, "expected " + want.str() + ", got no data (truncated file?)");
  // Validate the whole compressed-column structure before touching any entry:
  // matio passes corrupt column pointers and null arrays through unchanged.
  if (sp->jc == nullptr || static_cast<long>(sp->njc) != cols + 1)
    Fail(path, name,
         "expected " + std::to_string(cols + 1) + " column pointers, got " +
             std::to_string(sp->jc == nullptr ? 0 : sp->njc));
  if (sp->jc[0] != 0)
    Fail(path, name, "expected column pointer 0 to be 0, got " + std::to_string(sp->jc[0]));
  for (long j = 0; j < cols; ++j)
    if (sp->jc[j] > sp->jc[j + 1])
      Fail(path, name,
           "expected non-decreasing column pointers, got jc(" + std::to_string(j) +
               ") = " + std::to_string(sp->jc[j]) + " > jc(" + std::to_string(j + 1) +
               ") = " + std::to_string(sp->jc[j + 1]));
  const mat_uint32_t nnz = sp->jc[cols];
  if (nnz > sp->nzmax || nnz > sp->nir || nnz > sp->ndata ||
      nnz > static_cast<mat_uint32_t>(std::numeric_limits<int>::max()))
    Fail(path, name,
         "expected " + std::to_string(nnz) + " stored entries (jc(end)), got nzmax " +
             std::to_string(sp->nzmax) + ", " + std::to_string(sp->nir) + " row indices and " +
             std::to_string(sp->ndata) + " values (truncated or corrupt file?)");
  if (nnz > 0 && sp->ir == nullptr)
    Fail(path, name,
         "expected " + std::to_string(nnz) + " row indices, got none (truncated file?)");
  if (nnz > 0 && sp->data == nullptr)
    Fail(path, name, "expected " + std::to_string(nnz) + " values, got none (truncated file?)");
  if (nnz > 0 && v->data_type != MAT_T_DOUBLE)
    Fail(path, name,
         "expected double values, got data type " + std::to_string(static_cast<int>(v->data_type)));
  for (mat_uint32_t k = 0; k < nnz; ++k)
    if (static_cast<long>(sp->ir[k]) >= rows)
      Fail(path, name,
           "expected row indices below " + std::to_string(rows) + ", got " +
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

// ---------------------------------------------------------------------------
// The MAT-5 structure check, run before matio sees the file.
//
// matio trusts the sizes a file declares (an array's dimensions, a
// sub-element's byte count, the inflated size of a compressed variable) and
// allocates and inflates accordingly: a few corrupt bytes in a 2 kB file made
// it allocate gigabytes and spin for seconds (tests/data/bad_inputs/mat/
// fuzz_alloc_too_big.mat, fuzz_oom_8gb_allocation.mat,
// fuzz_timeout_corrupt_deflate.mat). CheckMat5Structure walks the header and
// every data element first, inflating compressed ones with zlib in 64 kB
// chunks (never holding a whole variable), and requires every declared size
// to be consistent with the bytes actually present:
//
//   - each element and sub-element fits inside its container (the file, the
//     inflated stream, the enclosing array);
//   - an array has the three leading sub-elements (flags, dimensions, name),
//     rank 2..kMaxRank, non-negative dimensions;
//   - a numeric or char array stores exactly prod(dims) values of its data
//     type; a sparse array is 2-D with cols+1 column pointers, whole 32-bit
//     row indices and no more values than row indices;
//   - cells and structs hold as many arrays as their dimensions (and fields)
//     say, nested at most kMaxNesting deep;
//   - a compressed element inflates without a zlib error to at least the
//     variable it declares, within kMaxDeflateRatio times its compressed size
//     and kMaxInflatedBytes for the whole file.
//
// So matio then allocates no more than the bytes present, and nothing here
// holds more than a few chunks. MATLAB 7.3 (HDF5) and version 4 files are
// rejected: the Maros–Meszaros files and WriteQpMat are MATLAB 5.

// Inflated bytes per file. Of the 137 Maros–Meszaros files, BOYD2 (1.0 MB)
// inflates the most, to 11.6 MB (docs/robustness.md); 256 MiB leaves a
// factor of 20.
constexpr std::uint64_t kMaxInflatedBytes = std::uint64_t{256} << 20;
// Inflated bytes per compressed byte: deflate cannot exceed 1032:1 (a 258-byte
// match per 2 bits); the Maros–Meszaros files reach 277:1 (CONT-300).
constexpr std::uint64_t kMaxDeflateRatio = 1032;
constexpr int kMaxRank = 32;
constexpr int kMaxNesting = 16;                     // cells/structs inside cells/structs
constexpr std::uint32_t kMaxFieldNameBytes = 4096;  // MATLAB writes 32 or 64
constexpr std::size_t kChunkBytes = 64 * 1024;

// MAT-5 data types (miINT8 ...) and array classes (mxCELL_CLASS ...).
enum : std::uint32_t {
  kMiInt8 = 1,
  kMiUint8 = 2,
  kMiInt16 = 3,
  kMiUint16 = 4,
  kMiInt32 = 5,
  kMiUint32 = 6,
  kMiSingle = 7,
  kMiDouble = 9,
  kMiInt64 = 12,
  kMiUint64 = 13,
  kMiMatrix = 14,
  kMiCompressed = 15,
  kMiUtf8 = 16,
  kMiUtf16 = 17,
  kMiUtf32 = 18,
};
enum : std::uint32_t {
  kCellClass = 1,
  kStructClass = 2,
  kObjectClass = 3,
  kCharClass = 4,
  kSparseClass = 5,
  kFirstNumericClass = 6,
  kLastNumericClass = 15,  // double ... uint64
};
constexpr std::uint32_t kComplexFlag = 0x0800;

// Bytes per value of a numeric data type; 0 for any other type.
std::uint32_t NumericTypeBytes(std::uint32_t type) {
  switch (type) {
    case kMiInt8:
    case kMiUint8:
      return 1;
    case kMiInt16:
    case kMiUint16:
      return 2;
    case kMiInt32:
    case kMiUint32:
    case kMiSingle:
      return 4;
    case kMiDouble:
    case kMiInt64:
    case kMiUint64:
      return 8;
    default:
      return 0;
  }
}

// A stream of bytes with a known source of errors.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // The next n bytes into `out` (discarded when out is null); false if the
  // source ends first.
  virtual bool Read(std::uint8_t* out, std::uint64_t n) = 0;
};

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

class FileSource : public ByteSource {
 public:
  FileSource(std::FILE* f, std::uint64_t size) : f_(f), left_(size) {}
  bool Read(std::uint8_t* out, std::uint64_t n) override {
    if (n > left_) return false;
    left_ -= n;
    if (out == nullptr) return std::fseek(f_, static_cast<long>(n), SEEK_CUR) == 0;
    return std::fread(out, 1, n, f_) == n;
  }
  std::uint64_t left() const { return left_; }

 private:
  std::FILE* f_;
  std::uint64_t left_;
};

// The inflated bytes of one miCOMPRESSED element, `compressed` bytes of
// `file`, inflated chunk by chunk. Throws MatFileError (prefix `where`) on a
// zlib error or beyond `cap` inflated bytes.
class InflateSource : public ByteSource {
 public:
  InflateSource(FileSource& file, std::uint64_t compressed, std::uint64_t cap, std::string where)
      : file_(file),
        compressed_left_(compressed),
        cap_(cap),
        where_(std::move(where)),
        in_(kChunkBytes),
        out_(kChunkBytes) {
    if (inflateInit(&z_) != Z_OK)
      throw MatFileError(where_ + ": expected zlib to start, got an error");
  }
  ~InflateSource() override { inflateEnd(&z_); }
  InflateSource(const InflateSource&) = delete;
  InflateSource& operator=(const InflateSource&) = delete;

  bool Read(std::uint8_t* out, std::uint64_t n) override {
    while (n > 0) {
      if (pos_ == end_ && !Refill()) return false;
      const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(n, end_ - pos_));
      if (out != nullptr) {
        std::copy(out_.begin() + pos_, out_.begin() + pos_ + k, out);
        out += k;
      }
      pos_ += k;
      n -= k;
    }
    return true;
  }
  std::uint64_t inflated() const { return inflated_; }
  std::uint64_t compressed_left() const { return compressed_left_; }

 private:
  bool Refill() {
    pos_ = end_ = 0;
    while (!ended_ && end_ == 0) {
      if (z_.avail_in == 0 && compressed_left_ > 0) {
        const std::size_t k =
            static_cast<std::size_t>(std::min<std::uint64_t>(compressed_left_, in_.size()));
        if (!file_.Read(in_.data(), k)) return false;
        compressed_left_ -= k;
        z_.next_in = in_.data();
        z_.avail_in = static_cast<uInt>(k);
      }
      z_.next_out = out_.data();
      z_.avail_out = static_cast<uInt>(out_.size());
      const int rc = inflate(&z_, Z_NO_FLUSH);
      end_ = out_.size() - z_.avail_out;
      inflated_ += end_;
      if (inflated_ > cap_)
        throw MatFileError(where_ + ": expected at most " + std::to_string(cap_) +
                         " bytes once inflated (the limit for its size), got more");
      if (rc == Z_STREAM_END) {
        ended_ = true;
      } else if (rc == Z_BUF_ERROR && z_.avail_in == 0 && compressed_left_ == 0) {
        return end_ > 0;  // the compressed data ends before the stream does
      } else if (rc != Z_OK) {
        throw MatFileError(
            where_ + ": expected valid zlib data, got " +
            (z_.msg != nullptr ? std::string(z_.msg) : "zlib error " + std::to_string(rc)));
      }
    }
    return end_ > 0;
  }

  FileSource& file_;
  std::uint64_t compressed_left_;
  std::uint64_t cap_;
  std::string where_;
  std::vector<std::uint8_t> in_, out_;
  std::size_t pos_ = 0, end_ = 0;
  std::uint64_t inflated_ = 0;
  bool ended_ = false;
  z_stream z_{};
};

// The bytes of one element's body: reads stop at its end.
class Body {
 public:
  Body(ByteSource& src, std::uint64_t size) : src_(src), left_(size) {}
  std::uint64_t left() const { return left_; }
  bool Read(std::uint8_t* out, std::uint64_t n) {
    if (n > left_) return false;
    left_ -= n;
    return src_.Read(out, n);
  }
  // A sub-body of n bytes, taken from this one (the caller reads it first).
  Body Take(std::uint64_t n) {
    left_ -= n;
    return Body(src_, n);
  }

 private:
  ByteSource& src_;
  std::uint64_t left_;
};

class Mat5Checker {
 public:
  Mat5Checker(const std::string& path, bool swap) : path_(path), swap_(swap) {}

  // The data elements after the 128-byte header.
  void CheckElements(FileSource& file) {
    std::uint64_t offset = 128, inflated_total = 0;
    while (file.left() >= 8) {
      const std::string at = "element at byte " + std::to_string(offset);
      Body rest(file, file.left());
      const Tag tag = ReadTag(rest, at);
      if (tag.small)
        Fail(at, "expected a miMATRIX (14) or miCOMPRESSED (15) element, got a small element");
      if (tag.type == kMiMatrix) {
        Body body = rest.Take(tag.bytes);
        CheckArray(body, 0, at);
        Skip(body, body.left(), at);
      } else if (tag.type == kMiCompressed) {
        const std::string where = "compressed " + at;
        const std::uint64_t cap =
            std::min(kMaxInflatedBytes - inflated_total, kMaxDeflateRatio * tag.bytes + 1024);
        InflateSource inflated(file, tag.bytes, cap, path_ + ": " + where);
        Body stream(inflated, std::numeric_limits<std::uint64_t>::max());
        const Tag inner = ReadTag(stream, where);
        if (inner.small || inner.type != kMiMatrix)
          Fail(where,
               "expected a miMATRIX (14) element inside, got type " + std::to_string(inner.type));
        if (8 + std::uint64_t{inner.bytes} > cap)
          Fail(where, "expected at most " + std::to_string(cap) + " bytes once inflated (" +
                          std::to_string(kMaxDeflateRatio) + " times its " +
                          std::to_string(tag.bytes) + " compressed bytes, at most " +
                          std::to_string(kMaxInflatedBytes) + " per file), got a variable of " +
                          std::to_string(inner.bytes) + " bytes");
        Body body = stream.Take(inner.bytes);
        CheckArray(body, 0, where);
        Skip(body, body.left(), where);
        inflated_total += inflated.inflated();
        // What matio does not inflate either: it seeks to the next element.
        file.Read(nullptr, inflated.compressed_left());
      } else {
        Fail(at, "expected a miMATRIX (14) or miCOMPRESSED (15) element, got type " +
                     std::to_string(tag.type));
      }
      offset += 8 + tag.bytes;
    }
  }

 private:
  struct Tag {
    std::uint32_t type = 0;
    std::uint32_t bytes = 0;
    bool small = false;
    std::uint8_t data[4] = {};
  };

  [[noreturn]] void Fail(const std::string& where, const std::string& msg) const {
    throw MatFileError(path_ + ": " + where + ": " + msg);
  }

  std::uint32_t U32(const std::uint8_t* p) const {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    if (swap_) v = (v >> 24) | ((v >> 8) & 0xff00) | ((v << 8) & 0xff0000) | (v << 24);
    return v;
  }

  void Skip(Body& body, std::uint64_t n, const std::string& where) {
    if (!body.Read(nullptr, n))
      Fail(where, "expected " + std::to_string(n) +
                      " more bytes, got the end of the data (truncated file?)");
  }

  // An element tag; checks that a (non-small) element's data fits in `body`.
  Tag ReadTag(Body& body, const std::string& where) {
    if (body.left() < 8)
      Fail(where, "expected an 8-byte element tag, got " + std::to_string(body.left()) + " bytes");
    std::uint8_t raw[8];
    if (!body.Read(raw, 8))
      Fail(where, "expected an 8-byte element tag, got the end of the data (truncated file?)");
    Tag tag;
    const std::uint32_t word = U32(raw);
    if ((word >> 16) != 0) {  // small element: type, size and up to 4 bytes in 8
      tag.small = true;
      tag.type = word & 0xffff;
      tag.bytes = word >> 16;
      if (tag.bytes > 4)
        Fail(where,
             "expected a small element of at most 4 bytes, got " + std::to_string(tag.bytes));
      std::memcpy(tag.data, raw + 4, 4);
      return tag;
    }
    tag.type = word;
    tag.bytes = U32(raw + 4);
    if (tag.bytes > body.left())
      Fail(where, "expected an element of at most " + std::to_string(body.left()) +
                      " bytes (what is left of its container), got one of " +
                      std::to_string(tag.bytes) + " (truncated or corrupt file?)");
    return tag;
  }

  // The data of `tag` into out (n bytes, n <= tag.bytes; null: discard), then
  // the rest of the element and its padding to 8 bytes.
  void ReadData(Body& body, const Tag& tag, std::uint8_t* out, std::size_t n,
                const std::string& where) {
    if (tag.small) {
      if (out != nullptr) std::memcpy(out, tag.data, std::min<std::size_t>(n, 4));
      return;
    }
    if (!body.Read(out, n))
      Fail(where,
           "expected " + std::to_string(n) + " bytes, got the end of the data (truncated file?)");
    const std::uint64_t rest = tag.bytes - n;
    const std::uint64_t padding = (8 - tag.bytes % 8) % 8;
    Skip(body, rest + std::min<std::uint64_t>(padding, body.left() - std::min(body.left(), rest)),
         where);
  }

  // One numeric (or char) part of `numel` values.
  void CheckValues(Body& body, std::uint64_t numel, bool is_char, const std::string& where,
                   const char* part) {
    const std::string what = where + ": " + part;
    if (body.left() == 0 && numel == 0) return;
    const Tag tag = ReadTag(body, what);
    const std::uint32_t size = NumericTypeBytes(tag.type);
    const bool utf =
        is_char && (tag.type == kMiUtf8 || tag.type == kMiUtf16 || tag.type == kMiUtf32);
    if (size == 0 && !utf)
      Fail(what, "expected a numeric data type (1-7, 9, 12, 13" +
                     std::string(is_char ? ", 16-18" : "") + "), got " + std::to_string(tag.type));
    if (utf) {
      const std::uint64_t lo = tag.type == kMiUtf8    ? numel
                               : tag.type == kMiUtf16 ? 2 * numel
                                                      : 4 * numel;
      if (tag.bytes < lo || tag.bytes > 4 * numel)
        Fail(what, "expected " + std::to_string(lo) + " to " + std::to_string(4 * numel) +
                       " bytes for " + std::to_string(numel) + " characters, got " +
                       std::to_string(tag.bytes));
    } else if (tag.bytes != numel * size) {
      Fail(what, "expected " + std::to_string(numel) + " values of " + std::to_string(size) +
                     " bytes (the dimensions' product), got " + std::to_string(tag.bytes) +
                     " bytes");
    }
    ReadData(body, tag, nullptr, 0, what);
  }

  // A 32-bit index array (sparse ir or jc); returns its number of entries.
  std::uint64_t CheckIndices(Body& body, const std::string& what) {
    const Tag tag = ReadTag(body, what);
    if (tag.type != kMiInt32 && tag.type != kMiUint32)
      Fail(what, "expected 32-bit integers (type 5 or 6), got type " + std::to_string(tag.type));
    if (tag.bytes % 4 != 0)
      Fail(what, "expected a multiple of 4 bytes, got " + std::to_string(tag.bytes));
    ReadData(body, tag, nullptr, 0, what);
    return tag.bytes / 4;
  }

  void CheckSparse(Body& body, const std::vector<std::uint32_t>& dims, bool complex,
                   const std::string& where) {
    if (dims.size() != 2)
      Fail(where, "expected a 2-D sparse array, got rank " + std::to_string(dims.size()));
    const std::uint64_t nir = CheckIndices(body, where + ": row indices");
    const std::uint64_t njc = CheckIndices(body, where + ": column pointers");
    if (njc != std::uint64_t{dims[1]} + 1)
      Fail(where + ": column pointers", "expected " + std::to_string(std::uint64_t{dims[1]} + 1) +
                                            " (columns + 1), got " + std::to_string(njc));
    for (int part = 0; part < (complex ? 2 : 1); ++part) {
      const std::string what = where + (part == 0 ? ": values" : ": imaginary values");
      if (body.left() == 0 && nir == 0) return;
      const Tag tag = ReadTag(body, what);
      const std::uint32_t size = NumericTypeBytes(tag.type);
      if (size == 0)
        Fail(what,
             "expected a numeric data type (1-7, 9, 12, 13), got " + std::to_string(tag.type));
      if (tag.bytes % size != 0 || tag.bytes / size > nir)
        Fail(what, "expected whole values of " + std::to_string(size) +
                       " bytes, at most one per row index (" + std::to_string(nir) + "), got " +
                       std::to_string(tag.bytes) + " bytes");
      ReadData(body, tag, nullptr, 0, what);
    }
  }

  // `count` arrays (cell elements or struct fields), each a miMATRIX element.
  void CheckChildren(Body& body, std::uint64_t count, int depth, const std::string& where) {
    if (depth + 1 > kMaxNesting)
      Fail(where, "expected cells and structs nested at most " + std::to_string(kMaxNesting) +
                      " deep, got deeper");
    if (count > body.left() / 8)
      Fail(where, "expected at most " + std::to_string(body.left() / 8) +
                      " elements (8 bytes each at least), got dimensions for " +
                      std::to_string(count));
    for (std::uint64_t k = 0; k < count; ++k) {
      const std::string what = where + " > element " + std::to_string(k);
      const Tag tag = ReadTag(body, what);
      if (tag.small || tag.type != kMiMatrix)
        Fail(what, "expected a miMATRIX (14) element, got type " + std::to_string(tag.type));
      Body child = body.Take(tag.bytes);
      if (child.left() > 0) CheckArray(child, depth + 1, what);
      Skip(child, child.left(), what);
    }
  }

  void CheckStruct(Body& body, std::uint64_t numel, int depth, const std::string& where) {
    const Tag len_tag = ReadTag(body, where + ": field name length");
    std::uint8_t raw[4] = {};
    if (len_tag.type != kMiInt32 || len_tag.bytes != 4)
      Fail(where + ": field name length", "expected one 32-bit integer, got type " +
                                              std::to_string(len_tag.type) + " of " +
                                              std::to_string(len_tag.bytes) + " bytes");
    ReadData(body, len_tag, raw, 4, where);
    const std::uint32_t len = U32(raw);
    if (len < 1 || len > kMaxFieldNameBytes)
      Fail(where + ": field name length",
           "expected 1 to " + std::to_string(kMaxFieldNameBytes) + ", got " + std::to_string(len));
    const Tag names = ReadTag(body, where + ": field names");
    if (names.type != kMiInt8 || names.bytes % len != 0)
      Fail(where + ": field names", "expected 8-bit characters in a multiple of " +
                                        std::to_string(len) + " bytes, got type " +
                                        std::to_string(names.type) + " of " +
                                        std::to_string(names.bytes) + " bytes");
    ReadData(body, names, nullptr, 0, where + ": field names");
    const std::uint64_t fields = names.bytes / len;
    if (fields > 0 && numel > body.left() / 8 / fields)
      Fail(where, "expected at most " + std::to_string(body.left() / 8) + " field values, got " +
                      std::to_string(fields) + " fields for " + std::to_string(numel) +
                      " elements");
    CheckChildren(body, numel * fields, depth, where);
  }

  // The body of one miMATRIX element: flags, dimensions, name, then the data
  // of its class.
  void CheckArray(Body& body, int depth, const std::string& at) {
    const Tag flags_tag = ReadTag(body, at + ": array flags");
    if (flags_tag.small || flags_tag.type != kMiUint32 || flags_tag.bytes != 8)
      Fail(at + ": array flags", "expected 8 bytes of type miUINT32 (6), got type " +
                                     std::to_string(flags_tag.type) + " of " +
                                     std::to_string(flags_tag.bytes) + " bytes");
    std::uint8_t flags[8];
    ReadData(body, flags_tag, flags, 8, at + ": array flags");
    const Tag dims_tag = ReadTag(body, at + ": dimensions");
    const std::uint32_t rank = dims_tag.bytes / 4;
    if (dims_tag.type != kMiInt32 || dims_tag.bytes % 4 != 0 || rank < 2 || rank > kMaxRank)
      Fail(at + ": dimensions",
           "expected 2 to " + std::to_string(kMaxRank) + " 32-bit integers (type 5), got type " +
               std::to_string(dims_tag.type) + " of " + std::to_string(dims_tag.bytes) + " bytes");
    std::uint8_t raw_dims[4 * kMaxRank];
    ReadData(body, dims_tag, raw_dims, dims_tag.bytes, at + ": dimensions");
    const Tag name_tag = ReadTag(body, at + ": name");
    if (name_tag.type != kMiInt8)
      Fail(at + ": name",
           "expected 8-bit characters (type 1), got type " + std::to_string(name_tag.type));
    std::uint8_t raw_name[64] = {};
    const std::size_t shown = std::min<std::size_t>(name_tag.bytes, sizeof(raw_name));
    ReadData(body, name_tag, raw_name, shown, at + ": name");
    std::string name;
    for (std::size_t k = 0; k < shown; ++k)
      name += std::isprint(raw_name[k]) ? static_cast<char>(raw_name[k]) : '?';
    const std::string where = depth == 0 && !name.empty() ? name + " (" + at + ")" : at;

    const std::uint32_t flags0 = U32(flags);
    const std::uint32_t class_type = flags0 & 0xff;
    const bool complex = (flags0 & kComplexFlag) != 0;
    std::vector<std::uint32_t> dims(rank);
    // prod(dims), saturated at 2^40: no element of < 2^32 bytes holds that many values.
    constexpr std::uint64_t kSaturated = std::uint64_t{1} << 40;
    std::uint64_t numel = 1;
    bool empty = false;
    for (std::uint32_t k = 0; k < rank; ++k) {
      const std::uint32_t d = U32(raw_dims + 4 * k);
      if (d > static_cast<std::uint32_t>(std::numeric_limits<std::int32_t>::max()))
        Fail(where, "expected non-negative dimensions, got " +
                        std::to_string(static_cast<std::int32_t>(d)) + " as dimension " +
                        std::to_string(k + 1));
      dims[k] = d;
      empty = empty || d == 0;
      numel = d != 0 && numel > kSaturated / d ? kSaturated : numel * d;
    }
    if (empty) numel = 0;
    if (class_type >= kFirstNumericClass && class_type <= kLastNumericClass) {
      CheckValues(body, numel, false, where, "values");
      if (complex) CheckValues(body, numel, false, where, "imaginary values");
    } else if (class_type == kCharClass) {
      CheckValues(body, numel, true, where, "characters");
    } else if (class_type == kSparseClass) {
      CheckSparse(body, dims, complex, where);
    } else if (class_type == kCellClass) {
      CheckChildren(body, numel, depth, where);
    } else if (class_type == kStructClass || class_type == kObjectClass) {
      if (class_type == kObjectClass) {
        const Tag cls = ReadTag(body, where + ": class name");
        if (cls.type != kMiInt8)
          Fail(where + ": class name",
               "expected 8-bit characters (type 1), got type " + std::to_string(cls.type));
        ReadData(body, cls, nullptr, 0, where + ": class name");
      }
      CheckStruct(body, numel, depth, where);
    } else {
      Fail(
          where,
          "expected an array class of 1 to 15 (cell, struct, object, char, sparse, numeric), got " +
              std::to_string(class_type));
    }
  }

  const std::string& path_;
  bool swap_;
};

// Throws MatFileError unless `path` is a MATLAB 5 MAT file whose elements are
// all consistent (see above).
void CheckMat5Structure(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw MatFileError(path + ": expected a readable MAT file, got an error opening it");
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw MatFileError(path + ": expected a readable MAT file, got an error reading its size");
  std::uint8_t header[128];
  if (size < 128 || std::fread(header, 1, 128, f.get()) != 128)
    throw MatFileError(path + ": expected a MATLAB 5 MAT file (a 128-byte header, then data), got " +
                     std::to_string(size) + " bytes");
  const bool little = header[126] == 'I' && header[127] == 'M';
  const bool big = header[126] == 'M' && header[127] == 'I';
  if (!little && !big)
    throw MatFileError(
        path +
        ": expected a MATLAB 5 MAT file (header ending in 'IM' or 'MI'), got a file without one");
  const unsigned version =
      little ? header[124] | (header[125] << 8) : (header[124] << 8) | header[125];
  if (version == 0x0200)
    throw MatFileError(path +
                     ": expected a MATLAB 5 MAT file, got MATLAB 7.3 (HDF5): save it with -v7");
  if (version != 0x0100)
    throw MatFileError(path + ": expected a MATLAB 5 MAT file (header version 0x0100), got version " +
                     std::to_string(version));
  const std::uint16_t probe = 1;
  std::uint8_t host_little;
  std::memcpy(&host_little, &probe, 1);
  FileSource file(f.get(), size - 128);
  Mat5Checker(path, little != (host_little == 1)).CheckElements(file);
}

}  // namespace

model::QpData ReadQpMat(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw MatFileError(path + ": expected a MAT file, got no such file");
  CheckMat5Structure(path);  // before matio trusts any size in it
  MatPtr mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw MatFileError(path + ": expected a MATLAB 5/7.3 MAT file, got an unreadable file");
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
  WriteVar(
      mat,
      Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), MAT_F_DONT_COPY_DATA),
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
  const SparseMatrix strict = qp.P.triangularView<Eigen::StrictlyUpper>();
  SparseMatrix P_full =
      SparseMatrix(qp.P.triangularView<Eigen::Upper>()) + SparseMatrix(strict.transpose());
  // Written next to `path` and renamed once complete: a failed write leaves
  // neither a partial file nor the temporary one.
  const std::string partial = path + ".partial";
  try {
    MatPtr mat(Mat_CreateVer(partial.c_str(), nullptr, MAT_FT_MAT5));
    if (!mat) throw MatFileError(path + ": expected a writable file, got an error creating it");
    WriteScalar(mat.get(), path, "n", qp.n());
    WriteScalar(mat.get(), path, "m", qp.m());
    WriteSparse(mat.get(), path, "P", P_full);
    WriteDense(mat.get(), path, "q", qp.q);
    WriteScalar(mat.get(), path, "r", qp.r);
    WriteSparse(mat.get(), path, "A", qp.A);
    WriteDense(mat.get(), path, "l", qp.l);
    WriteDense(mat.get(), path, "u", qp.u);
    if (Mat_Close(mat.release()) != 0)
      throw MatFileError(path + ": expected the file to be written, got an error closing it");
    std::error_code ec;
    std::filesystem::rename(partial, path, ec);
    if (ec) throw MatFileError(path + ": expected to write the file, got " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw;
  }
}

std::string QpNameFromPath(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

std::vector<std::string> ListQpFiles(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::is_regular_file(path)) return {path};
  if (!fs::is_directory(path))
    throw MatFileError(path + ": expected a .mat file or a directory, got neither");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(path))
    if (e.is_regular_file() && e.path().extension() == ".mat") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw MatFileError(path + ": expected a directory with .mat files, got none");
  return files;
}

}  // namespace steplab::qp
