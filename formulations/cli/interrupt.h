// What a steplab command undoes when SIGINT or SIGTERM ends it: the child
// processes it started (process_pool.h) are sent SIGTERM and waited for, the
// temporary result directories it was filling (result_set.h) are removed, and
// the process exits with 128 + the signal (130 for SIGINT, 143 for SIGTERM).
// SIGKILL cannot be handled: children die with their parent through
// PR_SET_PDEATHSIG (process_pool.h) and the next run on the same --out removes
// the temporaries left behind (result_set.h). Header-only; the handler uses
// only async-signal-safe calls (kill, waitpid, open, getdents64, unlinkat,
// _exit) on fixed tables filled before the signals can arrive.
#ifndef STEPLAB_CLI_INTERRUPT_H_
#define STEPLAB_CLI_INTERRUPT_H_

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/syscall.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <string>

namespace steplab::cli {

// Blocks SIGINT and SIGTERM for its lifetime (the tables below are changed
// with them blocked, so the handler never sees a half-written entry).
class InterruptsBlocked {
 public:
  InterruptsBlocked() {
    sigset_t s;
    sigemptyset(&s);
    sigaddset(&s, SIGINT);
    sigaddset(&s, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &s, &old_);
  }
  ~InterruptsBlocked() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  InterruptsBlocked(const InterruptsBlocked&) = delete;
  InterruptsBlocked& operator=(const InterruptsBlocked&) = delete;

 private:
  sigset_t old_;
};

namespace interrupt_detail {

inline constexpr int kMaxChildren = 512;
inline constexpr int kMaxDirs = 4;

struct DirSlot {
  bool used = false;
  char staging[PATH_MAX] = {};  // removed with everything in it
  char lock[PATH_MAX] = {};     // unlinked (held by this process)
};

inline volatile pid_t g_children[kMaxChildren] = {};
inline DirSlot g_dirs[kMaxDirs];
inline bool g_installed = false;

struct Dirent64 {
  ino64_t d_ino;
  off64_t d_off;
  unsigned short d_reclen;
  unsigned char d_type;
  char d_name[256];  // NUL-terminated, within d_reclen (never read past it)
};

// Removes `name` (relative to parent_fd) and, for a directory, everything in
// it, with system calls only. Entries that vanish or cannot be removed are
// skipped (the directory then stays).
inline void RemoveTreeAt(int parent_fd, const char* name, int depth) {
  if (unlinkat(parent_fd, name, 0) == 0 || errno == ENOENT) return;
  if (depth > 64) return;
  for (int pass = 0; pass < 8; ++pass) {  // entries removed while listing may be skipped
    const int fd = openat(parent_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return;
    alignas(8) char buf[4096];
    for (;;) {
      const long n = syscall(SYS_getdents64, fd, buf, sizeof(buf));
      if (n <= 0) break;
      for (long off = 0; off < n;) {
        const Dirent64* d = reinterpret_cast<const Dirent64*>(buf + off);
        off += d->d_reclen;
        if (std::strcmp(d->d_name, ".") == 0 || std::strcmp(d->d_name, "..") == 0) continue;
        RemoveTreeAt(fd, d->d_name, depth + 1);
      }
    }
    close(fd);
    if (unlinkat(parent_fd, name, AT_REMOVEDIR) == 0 || errno == ENOENT) return;
    if (errno != ENOTEMPTY && errno != EEXIST) return;
  }
}

inline void OnInterrupt(int sig) {
  for (int i = 0; i < kMaxChildren; ++i)
    if (g_children[i] > 0) kill(g_children[i], SIGTERM);
  for (int i = 0; i < kMaxChildren; ++i) {
    const pid_t pid = g_children[i];
    if (pid <= 0) continue;
    while (waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  for (DirSlot& d : g_dirs) {
    if (!d.used) continue;
    RemoveTreeAt(AT_FDCWD, d.staging, 0);
    if (d.lock[0] != '\0') unlink(d.lock);
  }
  _exit(128 + sig);
}

// Installs OnInterrupt for SIGINT and SIGTERM once (no SA_RESTART: a
// blocking waitpid returns so that nothing waits past the handler).
inline void InstallHandlers() {
  if (g_installed) return;
  struct sigaction sa;
  std::memset(&sa, 0, sizeof(sa));
  sa.sa_handler = OnInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  g_installed = true;
}

inline void CopyPath(char* dst, const std::string& src) {
  const size_t n = src.size() < PATH_MAX - 1 ? src.size() : PATH_MAX - 1;
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

}  // namespace interrupt_detail

// ---- used by process_pool.h and result_set.h (interrupts blocked) ----

// Records a running child: killed and waited for on SIGINT/SIGTERM. False
// when the table is full (the caller then does not start it).
inline bool RegisterChild(pid_t pid) {
  using namespace interrupt_detail;
  InstallHandlers();
  for (int i = 0; i < kMaxChildren; ++i) {
    if (g_children[i] == 0) {
      g_children[i] = pid;
      return true;
    }
  }
  return false;
}

inline void UnregisterChild(pid_t pid) {
  using namespace interrupt_detail;
  for (int i = 0; i < kMaxChildren; ++i)
    if (g_children[i] == pid) g_children[i] = 0;
}

// Records a temporary result directory and the lock file held for it;
// returns its slot, or -1 when every slot is taken.
inline int RegisterTemporaryDir(const std::string& staging, const std::string& lock) {
  using namespace interrupt_detail;
  InstallHandlers();
  for (int i = 0; i < kMaxDirs; ++i) {
    if (!g_dirs[i].used) {
      CopyPath(g_dirs[i].staging, staging);
      CopyPath(g_dirs[i].lock, lock);
      g_dirs[i].used = true;
      return i;
    }
  }
  return -1;
}

inline void UnregisterTemporaryDir(int slot) {
  if (slot >= 0 && slot < interrupt_detail::kMaxDirs) interrupt_detail::g_dirs[slot].used = false;
}

}  // namespace steplab::cli

#endif  // STEPLAB_CLI_INTERRUPT_H_
