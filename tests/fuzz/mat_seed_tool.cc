// Re-writes Maros–Meszaros MAT files uncompressed (WriteQpMat), so that the
// MAT fuzzer's seeds expose the variable layout instead of zlib streams:
//   mat_seed_tool OUT_DIR FILE.mat...
#include <cstdio>
#include <exception>
#include <string>

#include "qp/mat_io.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s OUT_DIR FILE.mat...\n", argv[0]);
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
