// Running the built `steplab` binary from a test: arguments quoted for the
// shell, stdout and stderr captured, exit status returned. The binary is
// ${STEPLAB_BINARY_DIR}/formulations/cli/steplab (the test target depends on it).
#ifndef STEPLAB_TESTS_ROBUSTNESS_RUN_STEPLAB_H_
#define STEPLAB_TESTS_ROBUSTNESS_RUN_STEPLAB_H_

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace steplab::robustness {

inline std::string SteplabBinary() { return STEPLAB_BINARY_DIR "/formulations/cli/steplab"; }

inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh, empty directory under the test's working directory.
inline std::string FreshDir(const std::string& name) {
  static std::atomic<int> counter{0};
  const std::filesystem::path dir = std::filesystem::current_path() /
      ("robustness_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

struct ProcessResult {
  int exit_status = -1;  // the process's exit status; 128 + N if killed by signal N
  std::string out, err;
};

// The shell command running steplab with `args`, output to files in `dir`.
inline std::string SteplabCommand(const std::vector<std::string>& args, const std::string& dir) {
  std::string cmd = ShellQuote(SteplabBinary());
  for (const auto& a : args) cmd += " " + ShellQuote(a);
  return cmd + " >" + ShellQuote(dir + "/stdout.txt") + " 2>" + ShellQuote(dir + "/stderr.txt") +
         " </dev/null";
}

inline int DecodeStatus(int raw) {
  if (raw == -1) return -1;
  if (WIFEXITED(raw)) return WEXITSTATUS(raw);
  if (WIFSIGNALED(raw)) return 128 + WTERMSIG(raw);
  return -1;
}

// Runs steplab with `args`; `dir` receives stdout.txt and stderr.txt.
inline ProcessResult RunSteplab(const std::vector<std::string>& args, const std::string& dir) {
  ProcessResult r;
  const int raw = std::system(SteplabCommand(args, dir).c_str());
  r.exit_status = DecodeStatus(raw);
  // A shell reports a child killed by signal N as exit status 128 + N.
  r.out = Slurp(dir + "/stdout.txt");
  r.err = Slurp(dir + "/stderr.txt");
  return r;
}

// Files under `dir` (recursively); an absent directory has none.
inline std::vector<std::string> FilesUnder(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) return files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir, ec))
    files.push_back(e.path().string());
  return files;
}

}  // namespace steplab::robustness

#endif  // STEPLAB_TESTS_ROBUSTNESS_RUN_STEPLAB_H_
