// The Maros–Meszaros MAT reader and writer.
#include "qp/mat_io.h"

#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "model/qp_data.h"
#include "test_problems.h"

namespace steplab::qp {
namespace {

namespace fs = std::filesystem;
const std::string kData = std::string(STEPLAB_SOURCE_DIR) + "/tests/data/maros_meszaros/";

std::string TempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("steplab_qp_" + name)).string();
}

// WriteQpMat then ReadQpMat through a temporary file.
model::QpData RoundTrip(const model::QpData& qp, const std::string& name) {
  const std::string path = TempPath(name);
  WriteQpMat(path, qp);
  model::QpData back = ReadQpMat(path);
  fs::remove(path);
  return back;
}

TEST(MatIo, ReadsHs21) {
  // HS21: min 0.01 x1² + x2² − 100 s.t. 10 x1 − x2 ≥ 10, 2 ≤ x1 ≤ 50, −50 ≤ x2 ≤ 50.
  const model::QpData qp = ReadQpMat(kData + "HS21.mat");
  ASSERT_EQ(qp.n(), 2);
  ASSERT_EQ(qp.m(), 3);
  EXPECT_DOUBLE_EQ(qp.P.coeff(0, 0), 0.02);
  EXPECT_DOUBLE_EQ(qp.P.coeff(1, 1), 2.0);
  EXPECT_EQ(qp.P.coeff(1, 0), 0.0);  // upper triangle only
  EXPECT_DOUBLE_EQ(qp.r, -100.0);
  EXPECT_DOUBLE_EQ(qp.A.coeff(0, 0), 10.0);
  EXPECT_DOUBLE_EQ(qp.A.coeff(0, 1), -1.0);
  EXPECT_DOUBLE_EQ(qp.l[0], 10.0);
  EXPECT_TRUE(model::IsInfiniteBound(qp.u[0]));
  EXPECT_DOUBLE_EQ(qp.l[1], 2.0);
  EXPECT_DOUBLE_EQ(qp.u[1], 50.0);
  EXPECT_NO_THROW(model::ValidateQpData(qp));
  EXPECT_EQ(QpNameFromPath(kData + "HS21.mat"), "HS21");
}

TEST(MatIo, WriteThenReadIsTheSameQp) {
  const model::QpData qp = testing::RandomQp(7, 5, 4, 21);
  const model::QpData back = RoundTrip(qp, "roundtrip.mat");
  EXPECT_EQ(back.n(), qp.n());
  EXPECT_EQ(back.m(), qp.m());
  EXPECT_EQ((Eigen::MatrixXd(back.P) - Eigen::MatrixXd(qp.P)).norm(), 0.0);
  EXPECT_EQ((Eigen::MatrixXd(back.A) - Eigen::MatrixXd(qp.A)).norm(), 0.0);
  EXPECT_EQ((back.q - qp.q).norm(), 0.0);
  EXPECT_EQ(back.r, qp.r);
  for (int i = 0; i < qp.m(); ++i) {
    EXPECT_EQ(model::IsInfiniteBound(back.l[i]), model::IsInfiniteBound(qp.l[i]));
    if (!model::IsInfiniteBound(qp.l[i])) {
      EXPECT_EQ(back.l[i], qp.l[i]);
    }
    if (!model::IsInfiniteBound(qp.u[i])) {
      EXPECT_EQ(back.u[i], qp.u[i]);
    }
  }
}

TEST(MatIo, MissingFileIsAnInputError) {
  EXPECT_THROW(ReadQpMat(kData + "NO_SUCH.mat"), MatFileError);
}

TEST(MatIo, TruncatedFileIsAnInputError) {
  std::ifstream in(kData + "QAFIRO.mat", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path = TempPath("truncated.mat");
  for (std::size_t keep : {std::size_t{10}, std::size_t{200}, bytes.size() / 2}) {
    {
      std::ofstream out(path, std::ios::binary);
      out.write(bytes.data(), static_cast<std::streamsize>(keep));
    }
    EXPECT_THROW(ReadQpMat(path), MatFileError) << "kept " << keep << " bytes";
  }
  fs::remove(path);
}

TEST(MatIo, MissingVariableIsNamed) {
  const std::string path = TempPath("missing.mat");
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(mat, nullptr);
  double two = 2;
  std::size_t dims[2] = {1, 1};
  for (const char* name : {"n", "m"}) {
    matvar_t* v = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &two, 0);
    Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
  }
  Mat_Close(mat);
  try {
    ReadQpMat(path);
    ADD_FAILURE() << "no exception";
  } catch (const MatFileError& e) {
    EXPECT_NE(std::string(e.what()).find(": P: expected"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

TEST(MatIo, WrongSizesAreReported) {
  model::QpData qp = testing::InequalityQp();
  const std::string path = TempPath("sizes.mat");
  WriteQpMat(path, qp);
  // Rewrite q with three entries.
  mat_t* mat = Mat_Open(path.c_str(), MAT_ACC_RDWR);
  ASSERT_NE(mat, nullptr);
  Mat_VarDelete(mat, "q");
  double q3[3] = {1, 2, 3};
  std::size_t dims[2] = {3, 1};
  matvar_t* v = Mat_VarCreate("q", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, q3, 0);
  Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE);
  Mat_VarFree(v);
  Mat_Close(mat);
  try {
    ReadQpMat(path);
    ADD_FAILURE() << "no exception";
  } catch (const MatFileError& e) {
    EXPECT_NE(std::string(e.what()).find("q: expected a dense real vector of 2 entries"),
              std::string::npos)
        << e.what();
  }
  fs::remove(path);
}

// Every file of a folder reads into a QP that passes ValidateQpData.
void ExpectAllRead(const std::vector<std::string>& files) {
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    try {
      const model::QpData qp = ReadQpMat(file);
      EXPECT_GE(qp.n(), 1);
      EXPECT_NO_THROW(model::ValidateQpData(qp, file));
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

TEST(MatIo, ReadsEveryInRepoMarosMeszarosFile) {
  const auto files = ListQpFiles(kData);
  ASSERT_GE(files.size(), 20u);
  ExpectAllRead(files);
}

// The whole Maros–Meszaros set, when there is a copy: $STEPLAB_MM_DIR, else
// ../shared/data/maros_meszaros next to the repository.
TEST(MatIo, ReadsEverySharedMarosMeszarosFile) {
  const char* env = std::getenv("STEPLAB_MM_DIR");
  const fs::path dir = env != nullptr && *env != '\0' ? fs::path(env)
                                                      : fs::path(STEPLAB_SOURCE_DIR) / ".." /
                                                            "shared" / "data" / "maros_meszaros";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no Maros–Meszaros set at " << dir;
  const auto files = ListQpFiles(dir.string());
  ASSERT_GE(files.size(), 1u);
  ExpectAllRead(files);
}

TEST(MatIo, WritesAndReadsAZeroHessianWithoutConstraints) {
  model::QpData qp;
  qp.P = model::SparseMatrix(3, 3);
  qp.q = Eigen::Vector3d(1, -2, 3);
  qp.A = model::SparseMatrix(0, 3);
  qp.l.resize(0);
  qp.u.resize(0);
  const model::QpData back = RoundTrip(qp, "zero_p.mat");
  EXPECT_EQ(back.n(), 3);
  EXPECT_EQ(back.m(), 0);
  EXPECT_EQ(back.P.nonZeros(), 0);
  EXPECT_EQ((back.q - qp.q).norm(), 0.0);
}

TEST(MatIo, WritesAndReadsALargerRandomQp) {
  const model::QpData qp = testing::RandomQp(300, 200, 100, 5);
  const model::QpData back = RoundTrip(qp, "random300.mat");
  EXPECT_EQ((Eigen::MatrixXd(back.A) - Eigen::MatrixXd(qp.A)).norm(), 0.0);
  EXPECT_EQ((Eigen::MatrixXd(back.P) - Eigen::MatrixXd(qp.P)).norm(), 0.0);
}

// MAT-5 files built byte by byte, to reach the structure check that runs
// before matio (mat_io.cc, CheckMat5Structure) with exactly one defect each.
class Mat5Bytes {
 public:
  explicit Mat5Bytes(bool big_endian = false) : big_(big_endian) {}

  std::string Header() const {
    std::string h = "MATLAB 5.0 MAT-file, written by steplab's mat_io_test";
    h.resize(116, ' ');
    h.append(8, '\0');
    h += big_ ? std::string("\x01\x00MI", 4) : std::string("\x00\x01IM", 4);
    return h;
  }
  std::string U32(std::uint32_t v) const { return Bytes(&v, 4); }
  std::string F64(double v) const { return Bytes(&v, 8); }
  // A data element: tag, data, padding to 8 bytes.
  std::string Element(std::uint32_t type, const std::string& data) const {
    std::string e = U32(type) + U32(static_cast<std::uint32_t>(data.size())) + data;
    e.append((8 - data.size() % 8) % 8, '\0');
    return e;
  }
  std::string ArrayHead(std::uint32_t class_type, std::uint32_t nzmax, std::uint32_t rows,
                        std::uint32_t cols, const std::string& name) const {
    return Element(6, U32(class_type) + U32(nzmax)) + Element(5, U32(rows) + U32(cols)) +
           Element(1, name);
  }
  std::string Doubles(const std::vector<double>& v) const {
    std::string s;
    for (double d : v) s += F64(d);
    return Element(9, s);
  }
  std::string Ints(const std::vector<std::uint32_t>& v) const {
    std::string s;
    for (std::uint32_t i : v) s += U32(i);
    return Element(5, s);
  }
  // A dense double matrix of rows×cols whose data is `values` (any count).
  std::string Dense(const std::string& name, std::uint32_t rows, std::uint32_t cols,
                    const std::vector<double>& values) const {
    return Element(14, ArrayHead(6, 0, rows, cols, name) + Doubles(values));
  }
  std::string Sparse(const std::string& name, std::uint32_t rows, std::uint32_t cols,
                     const std::vector<std::uint32_t>& ir, const std::vector<std::uint32_t>& jc,
                     const std::vector<double>& pr) const {
    return Element(14, ArrayHead(5, static_cast<std::uint32_t>(ir.size()), rows, cols, name) +
                           Ints(ir) + Ints(jc) + Doubles(pr));
  }
  // min x² + x  s.t.  0 ≤ x ≤ 1, with `q` given as its element.
  std::string Qp(const std::string& q) const {
    return Dense("n", 1, 1, {1}) + Dense("m", 1, 1, {1}) + Sparse("P", 1, 1, {0}, {0, 1}, {2}) + q +
           Dense("r", 1, 1, {0}) + Sparse("A", 1, 1, {0}, {0, 1}, {1}) + Dense("l", 1, 1, {0}) +
           Dense("u", 1, 1, {1});
  }
  // `data` as a miCOMPRESSED element: a zlib stream of one stored (not
  // compressed) deflate block, built by hand (RFC 1950/1951).
  std::string Compressed(const std::string& data) const {
    std::string z = "\x78\x01";
    z += '\x01';  // final block, stored
    const auto len = static_cast<std::uint16_t>(data.size());
    const auto nlen = static_cast<std::uint16_t>(~len);
    z += {static_cast<char>(len & 0xff), static_cast<char>(len >> 8),
          static_cast<char>(nlen & 0xff), static_cast<char>(nlen >> 8)};
    z += data;
    std::uint32_t a = 1, b = 0;  // Adler-32
    for (unsigned char c : data) {
      a = (a + c) % 65521;
      b = (b + a) % 65521;
    }
    const std::uint32_t adler = (b << 16) | a;
    for (int shift = 24; shift >= 0; shift -= 8) z += static_cast<char>((adler >> shift) & 0xff);
    return U32(15) + U32(static_cast<std::uint32_t>(z.size())) + z;  // not padded
  }

 private:
  std::string Bytes(const void* p, std::size_t n) const {
    std::string s(static_cast<const char*>(p), n);
    if (big_) std::reverse(s.begin(), s.end());
    return s;
  }
  bool big_;
};

std::string WriteBytes(const std::string& name, const std::string& bytes) {
  const std::string path = TempPath(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// ReadQpMat(bytes) throws an InputError naming the file and containing `fragment`.
void ExpectRejected(const std::string& name, const std::string& bytes,
                    const std::string& fragment) {
  const std::string path = WriteBytes(name, bytes);
  try {
    ReadQpMat(path);
    ADD_FAILURE() << name << ": accepted";
  } catch (const MatFileError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << "expected '" << fragment << "' in " << msg;
  }
  fs::remove(path);
}

TEST(MatIoStructure, HandBuiltFilesRead) {
  for (bool big : {false, true}) {
    const Mat5Bytes b(big);
    for (bool compressed : {false, true}) {
      const std::string q = b.Dense("q", 1, 1, {1});
      const std::string path =
          WriteBytes("hand.mat", b.Header() + b.Qp(compressed ? b.Compressed(q) : q));
      model::QpData qp;
      ASSERT_NO_THROW(qp = ReadQpMat(path))
          << "big endian " << big << ", compressed " << compressed;
      fs::remove(path);
      EXPECT_EQ(qp.n(), 1);
      EXPECT_EQ(qp.q[0], 1.0);
      EXPECT_EQ(qp.P.coeff(0, 0), 2.0);
      EXPECT_EQ(qp.u[0], 1.0);
    }
  }
}

TEST(MatIoStructure, DimensionsMustMatchTheStoredValues) {
  const Mat5Bytes b;
  ExpectRejected("dims.mat", b.Header() + b.Qp(b.Dense("q", 1000000, 1000, {1})),
                 "q (element at byte 376): values: expected 1000000000 values of 8 bytes");
  ExpectRejected("negative.mat", b.Header() + b.Qp(b.Dense("q", 0xffffff00u, 1, {1})),
                 "expected non-negative dimensions, got -256");
}

TEST(MatIoStructure, ElementsMustFitTheirContainer) {
  const Mat5Bytes b;
  std::string q = b.Dense("q", 1, 1, {1});
  q.replace(4, 4, b.U32(1u << 30));  // the miMATRIX declares 1 GiB
  ExpectRejected("huge_element.mat", b.Header() + b.Qp(q), "(truncated or corrupt file?)");
  const std::string whole = b.Header() + b.Qp(b.Dense("q", 1, 1, {1}));
  ExpectRejected("cut.mat", whole.substr(0, whole.size() - 20), "(truncated or corrupt file?)");
}

TEST(MatIoStructure, SparseColumnPointersMustMatchTheColumns) {
  const Mat5Bytes b;
  std::string file = b.Header() + b.Dense("n", 1, 1, {1}) + b.Dense("m", 1, 1, {1}) +
                     b.Sparse("P", 1, 1, {0}, {0, 1, 1, 1}, {2});
  ExpectRejected("jc.mat", file,
                 "P (element at byte 272): column pointers: expected 2 (columns + 1), got 4");
  file = b.Header() + b.Dense("n", 1, 1, {1}) + b.Dense("m", 1, 1, {1}) +
         b.Sparse("P", 1, 1, {0}, {0, 1}, {2, 3, 4});
  ExpectRejected("pr.mat", file, "at most one per row index (1)");
}

TEST(MatIoStructure, CompressedVariablesAreCheckedBeforeMatioInflatesThem) {
  const Mat5Bytes b;
  // A 100-byte stream declaring a 2e9-byte variable: more than 1032 times its size.
  std::string q = b.Dense("q", 250000000, 1, {1});
  q.replace(4, 4, b.U32(2000000000u));
  ExpectRejected("bomb.mat", b.Header() + b.Qp(b.Compressed(q)), "bytes once inflated");
  // A variable that declares more bytes than the stream holds.
  q = b.Dense("q", 1, 1, {1});
  q.replace(4, 4, b.U32(4000));
  ExpectRejected("short_stream.mat", b.Header() + b.Qp(b.Compressed(q)), "truncated file?");
  // Corrupt deflate data (the block type 3 does not exist).
  std::string z = b.Compressed(b.Dense("q", 1, 1, {1}));
  z[10] = '\x07';
  ExpectRejected("corrupt_deflate.mat", b.Header() + b.Qp(z),
                 "expected valid zlib data, got invalid block type");
}

TEST(MatIoStructure, OnlyMatlab5FilesAreRead) {
  const Mat5Bytes b;
  std::string header = b.Header();
  header[124] = '\x00';
  header[125] = '\x02';
  ExpectRejected("v73.mat", header + std::string(512, '\0'), "got MATLAB 7.3 (HDF5)");
  ExpectRejected("v4.mat", std::string(200, '\0'), "expected a MATLAB 5 MAT file");
  ExpectRejected("text.mat", std::string(100, 'x'), "a 128-byte header");
  ExpectRejected("top_level_int.mat", b.Header() + b.Ints({1, 2}),
                 "expected a miMATRIX (14) or miCOMPRESSED (15) element, got type 5");
}

TEST(MatIo, AFailedWriteLeavesNoFile) {
  const model::QpData qp = testing::InequalityQp();
  const fs::path dir = TempPath("no_such_dir");
  fs::remove_all(dir);
  const std::string path = (dir / "qp.mat").string();
  EXPECT_THROW(WriteQpMat(path, qp), MatFileError);
  EXPECT_FALSE(fs::exists(dir));
  model::QpData nan_qp = qp;
  nan_qp.q[0] = std::nan("");
  const std::string nan_path = TempPath("nan.mat");
  fs::remove(nan_path);
  EXPECT_THROW(WriteQpMat(nan_path, nan_qp), std::invalid_argument);
  EXPECT_FALSE(fs::exists(nan_path));
  EXPECT_FALSE(fs::exists(nan_path + ".partial"));
}

TEST(MatIo, AWriteReplacesTheFileAndLeavesNoTemporary) {
  const std::string path = TempPath("replace.mat");
  std::ofstream(path) << "old contents";
  WriteQpMat(path, testing::InequalityQp());
  EXPECT_FALSE(fs::exists(path + ".partial"));
  EXPECT_EQ(ReadQpMat(path).n(), 2);
  fs::remove(path);
}

TEST(MatIo, ListsDirectories) {
  const auto files = ListQpFiles(kData);
  EXPECT_GE(files.size(), 20u);
  EXPECT_TRUE(std::is_sorted(files.begin(), files.end()));
  EXPECT_THROW(ListQpFiles(kData + "nope"), MatFileError);
}

}  // namespace
}  // namespace steplab::qp
