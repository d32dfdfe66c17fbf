// Finding the figure scripts of the steplab commands: /usr/bin/python3 with
// matplotlib, and a script of lib/cli/ in the source tree or, once installed,
// in share/steplab (`steplab compare` and `steplab sweep`). Header-only.
#ifndef STEPLAB_CLI_PLOT_SCRIPT_H_
#define STEPLAB_CLI_PLOT_SCRIPT_H_

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#ifndef STEPLAB_SOURCE_DIR
#define STEPLAB_SOURCE_DIR "."
#endif
#ifndef STEPLAB_DATA_DIR
#define STEPLAB_DATA_DIR "."
#endif

namespace steplab::cli {

// True when /usr/bin/python3 exists and imports matplotlib.
inline bool MatplotlibFound() {
  return access("/usr/bin/python3", X_OK) == 0 &&
         std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
}

// lib/cli/<name> of the source tree if it is there, else share/steplab/<name>.
inline std::string PlotScriptPath(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path in_tree = fs::path(STEPLAB_SOURCE_DIR) / "lib/cli" / name;
  if (fs::exists(in_tree)) return in_tree.string();
  return (fs::path(STEPLAB_DATA_DIR) / name).string();
}

}  // namespace steplab::cli

#endif  // STEPLAB_CLI_PLOT_SCRIPT_H_
