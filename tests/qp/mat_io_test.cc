// The Maros–Meszaros MAT reader and writer.
#include <gtest/gtest.h>
#include <matio.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "qp/mat_io.h"
#include "scenario/input_error.h"
#include "test_problems.h"

namespace steplab::qp {
namespace {

namespace fs = std::filesystem;
const std::string kData = std::string(STEPLAB_SOURCE_DIR) + "/tests/data/maros_meszaros/";

std::string TempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("steplab_qp_" + name)).string();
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
  const std::string path = TempPath("roundtrip.mat");
  WriteQpMat(path, qp);
  const model::QpData back = ReadQpMat(path);
  fs::remove(path);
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
  EXPECT_THROW(ReadQpMat(kData + "NO_SUCH.mat"), scenario::InputError);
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
    EXPECT_THROW(ReadQpMat(path), scenario::InputError) << "kept " << keep << " bytes";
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
  } catch (const scenario::InputError& e) {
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
  } catch (const scenario::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("q: expected a dense real vector of 2 entries"),
              std::string::npos)
        << e.what();
  }
  fs::remove(path);
}

TEST(MatIo, ListsDirectories) {
  const auto files = ListQpFiles(kData);
  EXPECT_GE(files.size(), 20u);
  EXPECT_TRUE(std::is_sorted(files.begin(), files.end()));
  EXPECT_THROW(ListQpFiles(kData + "nope"), scenario::InputError);
}

}  // namespace
}  // namespace steplab::qp
