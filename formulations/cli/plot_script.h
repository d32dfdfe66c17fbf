// Finding the figure scripts of the steplab commands: /usr/bin/python3 with
// matplotlib, and a script of formulations/cli/ in the source tree or, once installed,
// in share/steplab (`steplab compare` and `steplab sweep`), run as a child
// process of process_pool.h (so Ctrl-C stops it and the command, and it dies
// with steplab). Header-only.
#ifndef STEPLAB_CLI_PLOT_SCRIPT_H_
#define STEPLAB_CLI_PLOT_SCRIPT_H_

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli/process_pool.h"

#ifndef STEPLAB_SOURCE_DIR
#define STEPLAB_SOURCE_DIR "."
#endif
#ifndef STEPLAB_DATA_DIR
#define STEPLAB_DATA_DIR "."
#endif

namespace steplab::cli {

// Runs argv (argv[0] a path) in `working_dir` with stdout and stderr to
// `output_file`; returns its exit status (128 + signal when killed).
inline int RunChild(const std::vector<std::string>& argv, const std::string& output_file,
                    const std::string& working_dir = "") {
  std::vector<Job> jobs(1);
  jobs[0].argv = argv;
  jobs[0].output_file = output_file;
  jobs[0].working_dir = working_dir;
  RunJobs(&jobs, 1, [](const Job&, int) {});
  return jobs[0].exit_code;
}

// True when /usr/bin/python3 exists and imports matplotlib.
inline bool MatplotlibFound() {
  return access("/usr/bin/python3", X_OK) == 0 &&
         RunChild({"/usr/bin/python3", "-c", "import matplotlib"}, "/dev/null") == 0;
}

// Runs /usr/bin/python3 SCRIPT . in `dir` (so the figures it lists in
// `log_file` are relative to dir); returns its exit status.
inline int RunFigureScript(const std::string& script, const std::string& dir,
                           const std::string& log_file) {
  return RunChild({"/usr/bin/python3", script, "."}, log_file, dir);
}

// formulations/cli/<name> of the source tree if it is there, else share/steplab/<name>.
inline std::string PlotScriptPath(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path in_tree = fs::path(STEPLAB_SOURCE_DIR) / "formulations/cli" / name;
  if (fs::exists(in_tree)) return in_tree.string();
  return (fs::path(STEPLAB_DATA_DIR) / name).string();
}

}  // namespace steplab::cli

#endif  // STEPLAB_CLI_PLOT_SCRIPT_H_
