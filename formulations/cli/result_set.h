// A command's output directory (--out DIR) as one result set (docs/file-formats.md,
// "Output directories"): the command writes every file into a fresh temporary
// sibling DIR.tmp-<pid>-XXXXXX (mkdtemp, same file system) and, when it has
// finished, swaps it into place in one rename (renameat2 RENAME_EXCHANGE when
// DIR exists, then the old set is removed). While it runs it holds an
// exclusive flock on DIR.lock, so a second run on the same DIR is refused
// (exit 2). A run that fails or is interrupted (SIGINT/SIGTERM, interrupt.h)
// removes its temporary and leaves DIR as it was; after a SIGKILL the next run
// on DIR removes the temporaries left behind. A rerun replaces the whole set:
// nothing of the previous run stays. Only a DIR that is absent, empty, or a
// steplab result (it holds the marker file .steplab-result, or a file that
// marks an older steplab's result of the same command) is replaced; any other
// directory is refused with exit 2. Header-only.
#ifndef STEPLAB_CLI_RESULT_SET_H_
#define STEPLAB_CLI_RESULT_SET_H_

#include <fcntl.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "cli/interrupt.h"
#include "scenario/input_error.h"

namespace steplab::cli {

// The file in every result directory steplab writes (its command and pid).
inline constexpr const char* kResultMarker = ".steplab-result";

struct ResultSetSpec {
  std::string flag = "--out";  // named in the messages
  std::string command;         // written into the marker, e.g. "simulate"
  // Files that mark an older steplab's result of this command (written before
  // the marker existed): such a directory is replaced too.
  std::vector<std::string> legacy_files;
  // Paths inside DIR that must survive the swap (sweep-merge's shard
  // directories under DIR/shards): copied into the new set, and not counted as
  // foreign content.
  std::vector<std::filesystem::path> keep;
};

class ResultSet {
 public:
  // Checks DIR and takes it: throws scenario::InputError (exit 2) for an empty
  // path, a path under a regular file, a DIR that is a file or a directory
  // that is not a steplab result, a DIR another run holds, and when the
  // temporary directory cannot be created (read-only or full file system,
  // no permission). Nothing is left behind when it throws.
  ResultSet(const std::string& out, ResultSetSpec spec);
  // Without Commit: the temporary directory is removed, DIR is untouched.
  ~ResultSet();
  ResultSet(const ResultSet&) = delete;
  ResultSet& operator=(const ResultSet&) = delete;

  // Where the command writes its files.
  const std::filesystem::path& dir() const { return staging_; }
  // DIR as given (for messages).
  const std::string& out() const { return out_given_; }
  // Writes the marker, copies the kept paths, swaps the set into place and
  // releases DIR. Throws std::runtime_error (exit 1) when the swap fails;
  // DIR then holds the previous set.
  void Commit();

 private:
  [[noreturn]] void Refuse(const std::string& expected, const std::string& got) const {
    throw scenario::InputError("command line: " + spec_.flag + ": expected " + expected +
                               ", got " + got);
  }
  std::filesystem::path Resolve(const std::string& out) const;
  void Lock();
  void Unlock();
  void CheckReplaceable() const;
  void RemoveStaleTemporaries() const;
  std::filesystem::path RelativeToOut(const std::filesystem::path& p) const {
    std::error_code ec;
    std::filesystem::path a = std::filesystem::weakly_canonical(std::filesystem::absolute(p), ec);
    if (ec) a = std::filesystem::absolute(p).lexically_normal();
    return a.lexically_relative(out_);
  }

  std::string out_given_;
  ResultSetSpec spec_;
  std::filesystem::path out_, lock_path_, staging_;
  int lock_fd_ = -1;
  int slot_ = -1;
  bool committed_ = false;
};

// ---- implementation ----

inline std::filesystem::path ResultSet::Resolve(const std::string& out) const {
  namespace fs = std::filesystem;
  if (out.empty()) Refuse("a directory path", "''");
  std::error_code ec;
  fs::path p = fs::absolute(out, ec);
  if (ec) Refuse("a usable directory path", "'" + out + "' (" + ec.message() + ")");
  p = p.lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // "a/b/" → "a/b"
  const fs::path canonical = fs::weakly_canonical(p, ec);  // follows symbolic links
  if (!ec) p = canonical;
  if (!p.has_filename() || p.filename() == "." || p.filename() == ".." || p == p.root_path())
    Refuse("a directory path with a name", "'" + out + "'");
  return p;
}

inline ResultSet::ResultSet(const std::string& out, ResultSetSpec spec)
    : out_given_(out), spec_(std::move(spec)) {
  namespace fs = std::filesystem;
  out_ = Resolve(out);
  const fs::path parent = out_.parent_path();
  std::error_code ec;
  // A component of the path that is a file (or missing and not creatable).
  for (fs::path a = parent; !a.empty() && a != a.root_path(); a = a.parent_path()) {
    if (fs::exists(a, ec) && !fs::is_directory(a, ec))
      Refuse("a directory path", "'" + out + "', under the file '" + a.string() + "'");
  }
  if (fs::exists(out_, ec) && !fs::is_directory(out_, ec))
    Refuse("a directory", "the file '" + out + "'");
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent))
    Refuse("a creatable directory", "'" + out + "' (cannot create '" + parent.string() +
                                        "': " + ec.message() + ")");
  lock_path_ = parent / (out_.filename().string() + ".lock");
  InterruptsBlocked blocked;
  Lock();
  try {
    CheckReplaceable();
    RemoveStaleTemporaries();
    std::string tmpl =
        (parent / (out_.filename().string() + ".tmp-" + std::to_string(getpid()) + "-XXXXXX"))
            .string();
    if (mkdtemp(tmpl.data()) == nullptr)
      Refuse("a writable directory", "'" + out + "' (cannot create '" + tmpl + "': " +
                                         std::strerror(errno) + ")");
    staging_ = tmpl;
    const mode_t mask = umask(0);  // mkdtemp makes 0700; a result is 0777 & ~umask
    umask(mask);
    chmod(staging_.c_str(), 0777 & ~mask);
    slot_ = RegisterTemporaryDir(staging_.string(), lock_path_.string());
  } catch (...) {
    Unlock();
    throw;
  }
}

inline ResultSet::~ResultSet() {
  if (committed_) return;
  std::error_code ec;
  {
    InterruptsBlocked blocked;
    if (!staging_.empty()) std::filesystem::remove_all(staging_, ec);
    UnregisterTemporaryDir(slot_);
    Unlock();
  }
}

// flock on DIR.lock, checking that the file locked is still the one at that
// path (a run that ends unlinks it: a run waiting on the old file retries).
inline void ResultSet::Lock() {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      Refuse("a writable directory", "'" + out_given_ + "' (cannot create '" +
                                         lock_path_.string() + "': " + std::strerror(errno) + ")");
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int why = errno;
      close(fd);
      if (why == EWOULDBLOCK)
        throw scenario::InputError("command line: " + spec_.flag +
                                   ": another steplab run holds '" + out_given_ + "' (" +
                                   lock_path_.string() + "); expected one run at a time per "
                                   "output directory");
      Refuse("a lockable directory", "'" + out_given_ + "' (flock: " + std::strerror(why) + ")");
    }
    struct stat held, now;
    if (fstat(fd, &held) == 0 && stat(lock_path_.c_str(), &now) == 0 &&
        held.st_ino == now.st_ino && held.st_dev == now.st_dev) {
      lock_fd_ = fd;
      return;
    }
    close(fd);  // unlinked by the run that held it: lock the new one
  }
  Refuse("a lockable directory", "'" + out_given_ + "' (the lock file keeps changing)");
}

inline void ResultSet::Unlock() {
  if (lock_fd_ < 0) return;
  unlink(lock_path_.c_str());  // while still held: see Lock
  close(lock_fd_);
  lock_fd_ = -1;
}

inline void ResultSet::CheckReplaceable() const {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(out_, ec)) return;
  if (fs::exists(out_ / kResultMarker, ec)) return;
  for (const std::string& f : spec_.legacy_files)
    if (fs::exists(out_ / f, ec)) return;
  std::string foreign;
  for (const auto& e : fs::directory_iterator(out_, ec)) {
    bool kept = false;
    for (const fs::path& k : spec_.keep) {
      const fs::path rel = RelativeToOut(k);
      kept = kept || (!rel.empty() && *rel.begin() == e.path().filename());
    }
    if (!kept) {
      foreign = e.path().filename().string();
      break;
    }
  }
  if (ec) Refuse("a readable directory", "'" + out_given_ + "' (" + ec.message() + ")");
  if (!foreign.empty())
    Refuse("an absent or empty directory, or a steplab result directory (steplab replaces it "
           "as a whole)",
           "'" + out_given_ + "', which holds '" + foreign + "' and no " + kResultMarker);
}

// Holding the lock, every DIR.tmp-* is a dead run's (SIGKILL, power loss).
inline void ResultSet::RemoveStaleTemporaries() const {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string prefix = out_.filename().string() + ".tmp-";
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(out_.parent_path(), ec))
    if (e.path().filename().string().rfind(prefix, 0) == 0) stale.push_back(e.path());
  for (const fs::path& p : stale) fs::remove_all(p, ec);
}

inline void ResultSet::Commit() {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const fs::path& k : spec_.keep) {
    const fs::path rel = RelativeToOut(k);
    if (rel.empty() || *rel.begin() == "..") continue;
    fs::create_directories((staging_ / rel).parent_path(), ec);
    fs::copy(out_ / rel, staging_ / rel, fs::copy_options::recursive, ec);
    if (ec) throw std::runtime_error(staging_.string() + ": cannot copy " + (out_ / rel).string() +
                                     " (" + ec.message() + ")");
  }
  {
    std::ofstream marker(staging_ / kResultMarker);
    marker << "{\"format\": \"steplab-result 1\", \"command\": \"" << spec_.command
           << "\", \"pid\": " << getpid() << "}\n";
    if (!marker) throw std::runtime_error((staging_ / kResultMarker).string() + ": write failed");
  }
  InterruptsBlocked blocked;
  if (fs::is_directory(out_, ec)) {
    // The new set in, the old one at the temporary's name (removed below, or
    // by the interrupt handler, which removes whatever is there).
    if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, out_.c_str(), RENAME_EXCHANGE) != 0) {
      if (errno != EINVAL && errno != ENOSYS)
        throw std::runtime_error(out_.string() + ": cannot swap the new results in (" +
                                 std::strerror(errno) + ")");
      // A file system without RENAME_EXCHANGE: old away, new in, old removed.
      std::string away = staging_.string() + ".old";
      if (rename(out_.c_str(), away.c_str()) != 0)
        throw std::runtime_error(out_.string() + ": cannot move the old results away (" +
                                 std::strerror(errno) + ")");
      if (rename(staging_.c_str(), out_.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        rename(away.c_str(), out_.c_str());
        throw std::runtime_error(out_.string() + ": cannot move the new results in (" + why + ")");
      }
      rename(away.c_str(), staging_.c_str());
    }
    fs::remove_all(staging_, ec);
  } else if (rename(staging_.c_str(), out_.c_str()) != 0) {
    throw std::runtime_error(out_.string() + ": cannot move the results into place (" +
                             std::strerror(errno) + ")");
  }
  committed_ = true;
  UnregisterTemporaryDir(slot_);
  Unlock();
}

// A JSON file's text for a result set: a string that is not UTF-8 gets U+FFFD
// rather than aborting the writer (paths are refused earlier, CheckUtf8Path).
template <typename Json>
std::string JsonText(const Json& j) {
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

// Paths go into JSON files, which must be UTF-8: a path that is not is refused
// (InputError naming `what`) before any work.
inline void CheckUtf8Path(const std::string& what, const std::string& path) {
  size_t i = 0;
  while (i < path.size()) {
    const unsigned char c = static_cast<unsigned char>(path[i]);
    const int n =
        c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : -1;
    bool ok = n >= 0;
    for (int k = 1; ok && k <= n; ++k)
      ok = i + k < path.size() && (static_cast<unsigned char>(path[i + k]) >> 6) == 0x2;
    if (!ok) {
      char byte[8];
      std::snprintf(byte, sizeof(byte), "0x%02X", c);
      throw scenario::InputError(what + ": expected a UTF-8 path (it is written into JSON "
                                 "files), got a path with the byte " + byte + " at offset " +
                                 std::to_string(i));
    }
    i += n + 1;
  }
}

}  // namespace steplab::cli

#endif  // STEPLAB_CLI_RESULT_SET_H_
