// Runs child processes (steplab subcommands) in parallel, at most `jobs` at a
// time, each with stdout and stderr sent to a file. Used by `steplab compare`
// and `steplab capability` so that runs share nothing (Ipopt/MUMPS are not
// thread-safe) and use every core. Header-only (the steplab executable is
// built from main.cc and *_command.cc files).
//
// Children do not outlive the parent: each is started by fork + exec with
// PR_SET_PDEATHSIG = SIGKILL (the kernel kills it when the parent dies, even
// by SIGKILL), and is recorded for the SIGINT/SIGTERM handler of interrupt.h,
// which sends it SIGTERM and waits for it before the parent exits 130/143.
#ifndef STEPLAB_CLI_PROCESS_POOL_H_
#define STEPLAB_CLI_PROCESS_POOL_H_

#include <fcntl.h>
#include <sys/prctl.h>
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

#include "cli/interrupt.h"

extern char** environ;

namespace steplab::cli {

struct Job {
  std::vector<std::string> argv;  // argv[0] is the program
  std::string output_file;        // stdout and stderr of the child
  std::string label;              // for the progress line
  std::string working_dir;        // "" = the parent's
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

// fork + exec of job.argv with its output file, /dev/null as stdin, and
// PR_SET_PDEATHSIG; returns the pid (recorded for interrupt.h), or -1. The
// child runs only async-signal-safe calls before exec (the parent may have
// threads); everything it needs is prepared here.
inline pid_t StartChild(const Job& job) {
  std::vector<std::string> args = job.argv;
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const char* out = job.output_file.c_str();
  const char* cwd = job.working_dir.empty() ? nullptr : job.working_dir.c_str();
  const pid_t parent = getpid();
  InterruptsBlocked blocked;  // the child must not run the parent's handler
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(137);  // the parent died before prctl
    const int in = open("/dev/null", O_RDONLY);
    const int fd = open(out, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (in < 0 || fd < 0) _exit(127);
    dup2(in, STDIN_FILENO);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    if (cwd != nullptr && chdir(cwd) != 0) _exit(127);
    execve(argv[0], argv.data(), environ);
    _exit(127);
  }
  if (pid < 0) return -1;
  if (!RegisterChild(pid)) {  // more children than the table holds: not run
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    return -1;
  }
  return pid;
}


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
      const pid_t pid = StartChild(job);
      if (pid < 0) {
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
    {
      InterruptsBlocked blocked;
      UnregisterChild(pid);
    }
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
