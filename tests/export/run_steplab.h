// Runs the built steplab executable (STEPLAB_EXE) and captures its output.
#ifndef STEPLAB_TESTS_EXPORT_RUN_STEPLAB_H_
#define STEPLAB_TESTS_EXPORT_RUN_STEPLAB_H_

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace steplab::test {

struct Result {
  int status = -1;
  std::string output;  // stdout and stderr
};

inline Result RunSteplab(const std::string& args) {
  const std::string cmd = std::string(STEPLAB_EXE) + " " + args + " 2>&1";
  Result r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), pipe)) > 0) r.output.append(buf, n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

inline std::string Scenario(const std::string& name) {
  return std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/" + name;
}

}  // namespace steplab::test

#endif  // STEPLAB_TESTS_EXPORT_RUN_STEPLAB_H_
