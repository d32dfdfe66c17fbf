// Runs child processes (steplab subcommands) in parallel, at most `jobs` at a
// time, each with stdout and stderr sent to a file. Used by `steplab compare`
// and `steplab capability` so that runs share nothing (Ipopt/MUMPS are not
// thread-safe) and use every core. Header-only (the steplab executable is
// built from main.cc and *_command.cc files).
#ifndef STEPLAB_CLI_PROCESS_POOL_H_
#define STEPLAB_CLI_PROCESS_POOL_H_

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace steplab::cli {

struct Job {
  std::vector<std::string> argv;  // argv[0] is the program
  std::string output_file;        // stdout and stderr of the child
  std::string label;              // for the progress line
  int exit_code = -1;             // filled in: exit status, or 128 + signal
  double wall_time_s = 0;
};

// Runs every job; calls on_done(job, finished_count) as each one ends (in the
// calling thread). Returns when all have finished.
void RunJobs(std::vector<Job>* jobs, int max_parallel,
             const std::function<void(const Job&, int)>& on_done);

// Path of the running executable (/proc/self/exe).
std::string SelfExecutable();

// Number of cores (at least 1).
int DefaultJobs();

// A progress reporter on stderr: rewrites one line when stderr is a terminal,
// prints one line per event otherwise; silent when quiet.
class Progress {
 public:
  Progress(int total, bool quiet);
  void Report(int done, const std::string& what);
  void Finish();

 private:
  int total_;
  bool quiet_, tty_;
};

// ---- implementation ----


inline std::string SelfExecutable() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) throw std::runtime_error("cannot resolve /proc/self/exe");
  buf[n] = '\0';
  return buf;
}

inline int DefaultJobs() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

inline void RunJobs(std::vector<Job>* jobs, int max_parallel,
             const std::function<void(const Job&, int)>& on_done) {
  using Clock = std::chrono::steady_clock;
  std::map<pid_t, std::pair<size_t, Clock::time_point>> running;
  size_t next = 0;
  int finished = 0;
  while (next < jobs->size() || !running.empty()) {
    while (next < jobs->size() && static_cast<int>(running.size()) < max_parallel) {
      Job& job = (*jobs)[next];
      posix_spawn_file_actions_t fa;
      posix_spawn_file_actions_init(&fa);
      posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, job.output_file.c_str(),
                                       O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
      posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
      std::vector<char*> argv;
      for (auto& a : job.argv) argv.push_back(a.data());
      argv.push_back(nullptr);
      pid_t pid = 0;
      const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&fa);
      if (rc != 0) {
        job.exit_code = 127;
        on_done(job, ++finished);
      } else {
        running[pid] = {next, Clock::now()};
      }
      ++next;
    }
    if (running.empty()) continue;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    Job& job = (*jobs)[it->second.first];
    job.wall_time_s = std::chrono::duration<double>(Clock::now() - it->second.second).count();
    job.exit_code = WIFEXITED(status) ? WEXITSTATUS(status)
                                      : (WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 255);
    running.erase(it);
    on_done(job, ++finished);
  }
}

inline Progress::Progress(int total, bool quiet)
    : total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}

inline void Progress::Report(int done, const std::string& what) {
  if (quiet_) return;
  if (tty_) {
    std::fprintf(stderr, "\r\033[K[%d/%d] %s", done, total_, what.c_str());
  } else {
    std::fprintf(stderr, "[%d/%d] %s\n", done, total_, what.c_str());
  }
  std::fflush(stderr);
}

inline void Progress::Finish() {
  if (!quiet_ && tty_) std::fprintf(stderr, "\n");
}


}  // namespace steplab::cli

#endif  // STEPLAB_CLI_PROCESS_POOL_H_
