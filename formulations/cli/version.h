// Which steplab this is: the project version and the git commit of the
// source at configure time (formulations/cli/CMakeLists.txt), written into
// summary.json and export.json (docs/file-formats.md) and printed by
// `steplab --version`.
#ifndef STEPLAB_CLI_VERSION_H_
#define STEPLAB_CLI_VERSION_H_

#include <string>

namespace steplab::cli {

const char* SteplabVersion();    // e.g. "0.1.0"
const char* SteplabGitCommit();  // 12 hex digits, "" outside a git checkout
// "steplab 0.1.0 (git abcdef012345)".
std::string VersionText();

}  // namespace steplab::cli

#endif  // STEPLAB_CLI_VERSION_H_
