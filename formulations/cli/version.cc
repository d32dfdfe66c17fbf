#include "cli/version.h"

// Set by formulations/cli/CMakeLists.txt (the project version; the git commit
// at configure time, "" outside a checkout) on this file only.
#ifndef STEPLAB_VERSION
#define STEPLAB_VERSION "unknown"
#endif
#ifndef STEPLAB_GIT_COMMIT
#define STEPLAB_GIT_COMMIT ""
#endif

namespace steplab::cli {

const char* SteplabVersion() { return STEPLAB_VERSION; }
const char* SteplabGitCommit() { return STEPLAB_GIT_COMMIT; }

std::string VersionText() {
  const std::string commit = SteplabGitCommit();
  return std::string("steplab ") + SteplabVersion() +
         (commit.empty() ? std::string() : " (git " + commit + ")");
}

}  // namespace steplab::cli
