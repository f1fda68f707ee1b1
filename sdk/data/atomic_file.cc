#include "data/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/error.h"

namespace lfd {
namespace {

std::atomic<int64_t> g_fault_after{-1};
std::atomic<int> g_fault_errno{0};
std::atomic<uint64_t> g_temp_counter{0};
constexpr int kIoSteps = 8;
std::atomic<int> g_step_fault[kIoSteps] = {};  // errno to inject once, 0 none
std::atomic<size_t> g_short_io{0};

// An injected failure of `step` (testing::set_io_fault): sets errno and
// returns true once.
bool injected(testing::IoStep step) {
  const int e = g_step_fault[static_cast<int>(step)].exchange(0);
  if (e == 0) return false;
  errno = e;
  return true;
}
size_t short_chunk(size_t n) {
  const size_t s = g_short_io.load();
  return s != 0 && n > s ? s : n;
}
int checked_fsync(int fd) {
  for (;;) {
    if (injected(testing::IoStep::kFsync)) {
      if (errno == EINTR) continue;
      return -1;
    }
    const int r = ::fsync(fd);
    if (r != 0 && errno == EINTR) continue;
    return r;
  }
}

std::string dir_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string base_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Writes everything or returns false with errno set.
bool write_all(int fd, const uint8_t* p, size_t n) {
  const int64_t fault_after = g_fault_after.load();
  size_t written = 0;
  while (written < n) {
    size_t chunk = n - written;
    if (fault_after >= 0) {
      if (static_cast<int64_t>(written) >= fault_after) {
        errno = g_fault_errno.load();
        return false;
      }
      const size_t left = static_cast<size_t>(fault_after - static_cast<int64_t>(written));
      if (chunk > left) chunk = left;
    }
    chunk = short_chunk(chunk);
    if (injected(testing::IoStep::kWrite)) {
      if (errno == EINTR) continue;
      return false;
    }
    const ssize_t w = ::write(fd, p + written, chunk);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (w == 0) {
      errno = EIO;
      return false;
    }
    written += static_cast<size_t>(w);
  }
  return true;
}

int open_unique_temp(const std::string& dir, const std::string& base, std::string* tmp_path) {
  for (int attempt = 0; attempt < 16; ++attempt) {
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    const uint64_t stamp = (static_cast<uint64_t>(ts.tv_sec) << 30) ^
                           static_cast<uint64_t>(ts.tv_nsec) ^ (g_temp_counter.fetch_add(1) << 40);
    // The base name is cut so that the temporary name stays below NAME_MAX.
    *tmp_path = strformat("%s/.%s.tmp-%ld-%016llx", dir.c_str(), base.substr(0, 200).c_str(),
                          static_cast<long>(getpid()), static_cast<unsigned long long>(stamp));
    // 0666 & ~umask, like any other file the host creates.
    if (injected(testing::IoStep::kOpenTemp)) return -1;
    const int fd = ::open(tmp_path->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

// The temporaries of earlier saves of `base` in `dir` that a killed process
// left behind (".<base>.tmp-<pid>-<hex>"): removed when their process is
// gone and they are older than kStaleSeconds, so a save that is still
// running elsewhere (another host on a shared file system, whose pid means
// nothing here) is never touched. Best effort: failures are ignored.
constexpr time_t kStaleSeconds = 600;
void remove_stale_temporaries(const std::string& dir, const std::string& base) {
  const std::string prefix = "." + base.substr(0, 200) + ".tmp-";
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return;
  const time_t now = ::time(nullptr);
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    // <pid>-<16 hex digits>, exactly as open_unique_temp names them.
    const std::string rest = name.substr(prefix.size());
    const size_t dash = rest.find('-');
    if (dash == 0 || dash == std::string::npos || rest.size() - dash - 1 != 16) continue;
    if (rest.find_first_not_of("0123456789") != dash ||
        rest.find_first_not_of("0123456789abcdef", dash + 1) != std::string::npos)
      continue;
    const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
    if (pid <= 0 || pid == static_cast<long>(getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or unknown
    const std::string full = dir + "/" + name;
    struct stat st {};
    if (::lstat(full.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    if (now - st.st_mtime < kStaleSeconds) continue;
    ::unlink(full.c_str());
  }
  ::closedir(d);
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  return "not a regular file";
}

// The file a save replaces: `path` itself, or, when it is a symbolic link,
// the link's final target (written through, the link kept), with the mode of
// the file it replaces, if there is one. Refuses targets that exist and are
// not regular files, and links to missing files.
struct SaveTarget {
  std::string path;
  bool exists = false;
  mode_t mode = 0;
};
SaveTarget save_target(const std::string& path) {
  SaveTarget t;
  t.path = path;
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return t;  // a new file (a bad directory: open says)
  if (S_ISLNK(st.st_mode)) {
    char resolved[PATH_MAX];
    if (::realpath(path.c_str(), resolved) == nullptr) {
      const int e = errno;
      fail(LFD_E_IO,
           "cannot write '%s': it is a symbolic link whose target cannot be resolved (%s)",
           path.c_str(), std::strerror(e));
    }
    t.path = resolved;
    if (::stat(t.path.c_str(), &st) != 0) return t;
  }
  if (!S_ISREG(st.st_mode))
    fail(LFD_E_IO, "cannot write '%s': it is %s; lfd saves replace regular files only",
         path.c_str(), kind_of(st.st_mode));
  t.exists = true;
  t.mode = st.st_mode;
  return t;
}

}  // namespace

namespace testing {
void set_write_fault(int64_t fail_after_bytes, int err) {
  g_fault_errno.store(err);
  g_fault_after.store(fail_after_bytes < 0 ? -1 : fail_after_bytes);
}
void set_io_fault(IoStep step, int err) { g_step_fault[static_cast<int>(step)].store(err); }
void set_short_io(size_t short_bytes) { g_short_io.store(short_bytes); }
void clear_io_faults() {
  for (auto& f : g_step_fault) f.store(0);
  g_short_io.store(0);
  set_write_fault(-1, 0);
}
}  // namespace testing

void write_file_atomic(const std::string& requested, const void* data, size_t size) {
  if (requested.empty()) fail(LFD_E_INVALID_ARGUMENT, "file path is empty");
  if (requested.back() == '/')
    fail(LFD_E_INVALID_ARGUMENT, "file path '%s' names a directory", requested.c_str());
  if (data == nullptr && size != 0) fail(LFD_E_INVALID_ARGUMENT, "data to write is NULL");
  const SaveTarget target = save_target(requested);
  const std::string& path = target.path;
  const std::string dir = dir_of(path);
  std::string tmp;
  const int fd = open_unique_temp(dir, base_of(path), &tmp);
  if (fd < 0) {
    const int e = errno;
    fail(LFD_E_IO, "cannot write '%s': cannot create a temporary file in '%s': %s", path.c_str(),
         dir.c_str(), std::strerror(e));
  }
  // A replaced file keeps its permission bits.
  if (target.exists) (void)::fchmod(fd, target.mode & 07777);
  const char* step = nullptr;
  if (!write_all(fd, static_cast<const uint8_t*>(data), size)) {
    step = "write";
  } else if (checked_fsync(fd) != 0) {
    step = "fsync";
  }
  int e = errno;
  const bool close_injected = injected(testing::IoStep::kClose);
  const int injected_errno = errno;
  const int closed = ::close(fd);  // always: the descriptor must not leak
  if (step == nullptr && (close_injected || closed != 0)) {
    step = "close";
    e = close_injected ? injected_errno : errno;
  }
  if (step == nullptr &&
      (injected(testing::IoStep::kRename) || ::rename(tmp.c_str(), path.c_str()) != 0)) {
    step = "rename";
    e = errno;
  }
  if (step != nullptr) {
    ::unlink(tmp.c_str());
    fail(LFD_E_IO, "cannot write '%s' (%s failed): %s; the previous file is unchanged",
         path.c_str(), step, std::strerror(e));
  }
  // The new file is in place: what killed saves of it left can go.
  remove_stale_temporaries(dir, base_of(path));
  // Make the rename itself durable. Some file systems refuse fsync on a
  // directory (EINVAL): nothing more can be done.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    const int r = injected(testing::IoStep::kDirFsync) ? -1 : ::fsync(dfd);
    e = errno;
    ::close(dfd);
    if (r != 0 && e != EINVAL && e != EROFS)
      fail(LFD_E_IO, "wrote '%s' but could not fsync directory '%s': %s", path.c_str(), dir.c_str(),
           std::strerror(e));
  }
}

std::vector<uint8_t> read_file(const std::string& path) {
  if (path.empty()) fail(LFD_E_INVALID_ARGUMENT, "file path is empty");
  // O_NONBLOCK: opening a FIFO without a writer must not wait; anything but
  // a regular file is refused below, and regular files ignore the flag.
  const int fd = injected(testing::IoStep::kOpenRead)
                     ? -1
                     : ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int e = errno;
    fail(LFD_E_IO, "cannot open '%s': %s", path.c_str(), std::strerror(e));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    fail(LFD_E_IO, "cannot stat '%s': %s", path.c_str(), std::strerror(e));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    fail(LFD_E_IO, "cannot read '%s': it is %s, not a regular file", path.c_str(),
         kind_of(st.st_mode));
  }
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  if (size > kMaxFileBytes) {
    ::close(fd);
    fail(LFD_E_FORMAT, "'%s' has %llu bytes; an lfd file (or shard) has at most %llu", path.c_str(),
         static_cast<unsigned long long>(size), static_cast<unsigned long long>(kMaxFileBytes));
  }
  std::vector<uint8_t> out;
  try {
    out.resize(static_cast<size_t>(size));
  } catch (...) {
    ::close(fd);
    throw;
  }
  size_t got = 0;
  while (got < out.size()) {
    const ssize_t r = injected(testing::IoStep::kRead)
                          ? -1
                          : ::read(fd, out.data() + got, short_chunk(out.size() - got));
    if (r < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      fail(LFD_E_IO, "cannot read '%s': %s", path.c_str(), std::strerror(e));
    }
    if (r == 0) break;  // shrank while reading: the envelope check reports it
    got += static_cast<size_t>(r);
  }
  ::close(fd);
  out.resize(got);
  return out;
}

}  // namespace lfd
