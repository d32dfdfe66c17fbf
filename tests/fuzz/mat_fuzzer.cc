// libFuzzer target: the Maros–Meszaros MAT reader (solvers/qp/mat_io) on
// arbitrary bytes written to a file.
//
// The property (issue 10): ReadQpMat either returns a QP that passes
// model::ValidateQpData, or throws qp::MatFileError whose message names
// the file. Any other exception, a crash, a sanitizer report, a hang or an
// oversized allocation (ReadQpMat checks every size the file declares before
// matio allocates; ASan's default is to abort on a malloc it cannot serve) is
// a defect.
#include <matio.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "model/qp_data.h"
#include "qp/mat_io.h"

namespace {

[[noreturn]] void Violated(const char* what, const std::string& detail = "") {
  std::fprintf(stderr, "fuzz_mat: property violated: %s %s\n", what, detail.c_str());
  std::abort();
}

// One file per fuzzing process (parallel jobs must not share it).
const std::string& InputPath() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/steplab_fuzz_mat_" +
           std::to_string(getpid()) + ".mat";
  }();
  return path;
}

struct RemoveAtExit {
  ~RemoveAtExit() { std::remove(InputPath().c_str()); }
} remove_at_exit;

}  // namespace

// matio logs every problem it meets on stderr; that would drown libFuzzer's
// output (and slow it down). FUZZ_MAT_VERBOSE=1 keeps the messages.
static void QuietLog(int, char*) {}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* verbose = std::getenv("FUZZ_MAT_VERBOSE");
  if (verbose == nullptr || *verbose == '0') Mat_LogInitFunc("fuzz_mat", QuietLog);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = InputPath();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) Violated("cannot write the input file", path);
  if (size > 0 && std::fwrite(data, 1, size, f) != size) Violated("short write", path);
  std::fclose(f);
  try {
    const steplab::model::QpData qp = steplab::qp::ReadQpMat(path);
    try {
      steplab::model::ValidateQpData(qp, path);
    } catch (const std::invalid_argument& e) {
      Violated("ReadQpMat accepted a QP that ValidateQpData rejects:", e.what());
    }
  } catch (const steplab::qp::MatFileError& e) {
    const std::string msg = e.what();
    if (msg.rfind(path + ":", 0) != 0) Violated("message must name the file:", msg);
  }
  return 0;
}
