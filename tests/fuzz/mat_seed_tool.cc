// Writes the MAT fuzzer's seeds (tests/fuzz/seeds/mat/):
//   mat_seed_tool OUT_DIR FILE.mat...      re-writes Maros–Meszaros files
//       uncompressed (WriteQpMat), so that mutations reach the variable
//       layout instead of zlib streams;
//   mat_seed_tool --extras OUT.mat FILE.mat  copies FILE (uncompressed) and
//       adds a struct, a cell, char arrays and a compressed vector, so that
//       mutations also reach the structure check's cell/struct/char paths.
#include <matio.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "qp/mat_io.h"

namespace {

int WriteExtras(const char* out_path, const char* in_path) {
  mat_t* in = Mat_Open(in_path, MAT_ACC_RDONLY);
  mat_t* out = Mat_CreateVer(out_path, nullptr, MAT_FT_MAT5);
  if (in == nullptr || out == nullptr) {
    std::fprintf(stderr, "cannot open %s or create %s\n", in_path, out_path);
    return 1;
  }
  for (matvar_t* v = Mat_VarReadNext(in); v != nullptr; v = Mat_VarReadNext(in)) {
    Mat_VarWrite(out, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
  }
  std::size_t d1x4[2] = {1, 4}, d1x1[2] = {1, 1}, d2x2[2] = {2, 2}, d2x1[2] = {2, 1},
              d4x1[2] = {4, 1};
  char title[] = "seed";
  double four[4] = {1, 2, 3, 4}, seven = 7;
  const char* fields[2] = {"title", "size"};
  matvar_t* info = Mat_VarCreateStruct("info", 2, d1x1, fields, 2);
  Mat_VarSetStructFieldByName(info, "title", 0,
                              Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, d1x4, title, 0));
  Mat_VarSetStructFieldByName(info, "size", 0,
                              Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d2x2, four, 0));
  Mat_VarWrite(out, info, MAT_COMPRESSION_NONE);
  Mat_VarFree(info);
  matvar_t* notes = Mat_VarCreate("notes", MAT_C_CELL, MAT_T_CELL, 2, d2x1, nullptr, 0);
  Mat_VarSetCell(notes, 0, Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d1x1, &seven, 0));
  Mat_VarSetCell(notes, 1, Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, d1x4, title, 0));
  Mat_VarWrite(out, notes, MAT_COMPRESSION_NONE);
  Mat_VarFree(notes);
  matvar_t* qz = Mat_VarCreate("qz", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d4x1, four, 0);
  Mat_VarWrite(out, qz, MAT_COMPRESSION_ZLIB);
  Mat_VarFree(qz);
  Mat_Close(out);
  Mat_Close(in);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "--extras") == 0) return WriteExtras(argv[2], argv[3]);
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s OUT_DIR FILE.mat... | --extras OUT.mat FILE.mat\n", argv[0]);
    return 2;
  }
  const std::string out_dir = argv[1];
  for (int i = 2; i < argc; ++i) {
    try {
      const auto qp = steplab::qp::ReadQpMat(argv[i]);
      steplab::qp::WriteQpMat(out_dir + "/" + steplab::qp::QpNameFromPath(argv[i]) + ".mat", qp);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
  }
  return 0;
}
