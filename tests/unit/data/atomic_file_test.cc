#include "data/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "data_test_util.h"

namespace lfd {
namespace {

using test::expect_error;
using test::list_dir;
using test::TempDir;

std::vector<uint8_t> bytes(size_t n, uint8_t seed) {
  std::vector<uint8_t> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<uint8_t>(seed + i * 31);
  return v;
}

struct FaultOff {
  ~FaultOff() { testing::set_write_fault(-1, 0); }
};

TEST(AtomicFile, WritesAndReadsBack) {
  TempDir dir;
  const std::string path = dir.file("a.bin");
  const auto data = bytes(10000, 1);
  write_file_atomic(path, data.data(), data.size());
  EXPECT_EQ(read_file(path), data);
  const auto data2 = bytes(10, 9);
  write_file_atomic(path, data2.data(), data2.size());
  EXPECT_EQ(read_file(path), data2);
  write_file_atomic(path, nullptr, 0);
  EXPECT_TRUE(read_file(path).empty());
  EXPECT_EQ(list_dir(dir.path()), std::vector<std::string>{"a.bin"});
}

// A pid that no process has: a child's, after it was reaped.
pid_t dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int status = 0;
  waitpid(pid, &status, 0);
  return pid;
}

void touch(const std::string& path, time_t age_seconds) {
  std::ofstream(path) << "partial";
  const time_t t = time(nullptr) - age_seconds;
  const timespec times[2] = {{t, 0}, {t, 0}};
  ASSERT_EQ(utimensat(AT_FDCWD, path.c_str(), times, 0), 0);
}

TEST(AtomicFile, StaleTemporariesOfKilledSavesAreRemovedByTheNextSave) {
  TempDir dir;
  const std::string path = dir.file("d.lfdd");
  const std::string dead = std::to_string(dead_pid()), me = std::to_string(getpid());
  const std::string stale = ".d.lfdd.tmp-" + dead + "-00000000000000ab";
  const std::string recent = ".d.lfdd.tmp-" + dead + "-00000000000000cd";  // may be running
  const std::string alive = ".d.lfdd.tmp-" + me + "-00000000000000ef";     // this process's
  const std::string other = ".e.lfdd.tmp-" + dead + "-00000000000000ab";   // another target's
  const std::string odd = ".d.lfdd.tmp-" + dead + "-not-ours";             // not our pattern
  touch(dir.file(stale), 3600);
  touch(dir.file(recent), 10);
  touch(dir.file(alive), 3600);
  touch(dir.file(other), 3600);
  touch(dir.file(odd), 3600);
  const auto data = bytes(100, 3);
  write_file_atomic(path, data.data(), data.size());
  std::vector<std::string> expected = {recent, alive, other, odd, "d.lfdd"};
  std::sort(expected.begin(), expected.end());
  std::vector<std::string> left = list_dir(dir.path());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, expected) << "only the old temporary of a gone process is removed";
}

TEST(AtomicFile, ReplacedFileKeepsItsPermissions) {
  TempDir dir;
  const std::string path = dir.file("mode.bin");
  const auto data = bytes(10, 1);
  write_file_atomic(path, data.data(), data.size());
  ASSERT_EQ(chmod(path.c_str(), 0640), 0);
  write_file_atomic(path, data.data(), data.size());
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
}

TEST(AtomicFile, LongFileNamesWork) {
  TempDir dir;
  const std::string path = dir.file(std::string(250, 'n'));
  const auto data = bytes(10, 1);
  write_file_atomic(path, data.data(), data.size());
  EXPECT_EQ(read_file(path), data);
}

TEST(AtomicFile, RelativePathInCurrentDirectory) {
  TempDir dir;
  char old[4096];
  ASSERT_NE(getcwd(old, sizeof old), nullptr);
  ASSERT_EQ(chdir(dir.path().c_str()), 0);
  const auto data = bytes(5, 3);
  write_file_atomic("rel.bin", data.data(), data.size());
  EXPECT_EQ(read_file("rel.bin"), data);
  ASSERT_EQ(chdir(old), 0);
}

TEST(AtomicFile, SimulatedEnospcKeepsOldFileAndLeavesNoTemp) {
  TempDir dir;
  FaultOff off;
  const std::string path = dir.file("keep.bin");
  const auto old = bytes(5000, 7);
  write_file_atomic(path, old.data(), old.size());
  const auto fresh = bytes(8000, 99);
  for (int64_t after : {int64_t{0}, int64_t{1}, int64_t{4096}, int64_t{7999}}) {
    testing::set_write_fault(after, ENOSPC);
    expect_error(LFD_E_IO, "No space left on device",
                 [&] { write_file_atomic(path, fresh.data(), fresh.size()); });
    EXPECT_EQ(read_file(path), old) << "fault after " << after;
    EXPECT_EQ(list_dir(dir.path()), std::vector<std::string>{"keep.bin"});
  }
  testing::set_write_fault(-1, 0);
  write_file_atomic(path, fresh.data(), fresh.size());
  EXPECT_EQ(read_file(path), fresh);
}

TEST(AtomicFile, FaultOnNewFileLeavesNothing) {
  TempDir dir;
  FaultOff off;
  testing::set_write_fault(10, EIO);
  const auto data = bytes(100, 1);
  expect_error(LFD_E_IO, dir.file("new.bin"),
               [&] { write_file_atomic(dir.file("new.bin"), data.data(), data.size()); });
  EXPECT_TRUE(list_dir(dir.path()).empty());
}

// Tries to replace `path` in a directory the process may not write to and
// returns 0 when that failed with LFD_E_IO / EACCES. As root (which ignores
// permissions) the attempt runs in a child process that drops to "nobody".
int try_write_unwritable(const std::string& path, const std::vector<uint8_t>& data) {
  auto attempt = [&]() -> int {
    try {
      write_file_atomic(path, data.data(), data.size());
      return 1;
    } catch (const Error& e) {
      if (e.code() != LFD_E_IO) return 2;
      if (std::string(e.what()).find("Permission denied") == std::string::npos) return 3;
      return 0;
    }
  };
  if (geteuid() != 0) return attempt();
  const pid_t pid = fork();
  if (pid == 0) {
    if (setgid(65534) != 0 || setuid(65534) != 0) _exit(4);
    _exit(attempt());
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return 5;
  return WEXITSTATUS(status);
}

TEST(AtomicFile, UnwritableDirectoryKeepsOldFile) {
  TempDir dir;
  const std::string sub = dir.file("ro");
  ASSERT_EQ(mkdir(sub.c_str(), 0755), 0);
  const std::string path = sub + "/ro.bin";
  const auto old = bytes(100, 5);
  write_file_atomic(path, old.data(), old.size());
  ASSERT_EQ(chmod(path.c_str(), 0666), 0);  // the file itself is writable
  ASSERT_EQ(chmod(sub.c_str(), 0555), 0);   // its directory is not
  ASSERT_EQ(chmod(dir.path().c_str(), 0755), 0);
  EXPECT_EQ(try_write_unwritable(path, bytes(50, 6)), 0);
  ASSERT_EQ(chmod(sub.c_str(), 0755), 0);
  EXPECT_EQ(read_file(path), old);
  EXPECT_EQ(list_dir(sub), std::vector<std::string>{"ro.bin"});
}

TEST(AtomicFile, MissingDirectoryFails) {
  TempDir dir;
  const auto data = bytes(10, 1);
  expect_error(LFD_E_IO, "No such file or directory",
               [&] { write_file_atomic(dir.file("no/such/dir/x.bin"), data.data(), data.size()); });
}

TEST(AtomicFile, TargetIsADirectoryIsRefusedAndLeftAlone) {
  TempDir dir;
  ASSERT_EQ(mkdir(dir.file("d").c_str(), 0755), 0);
  const auto data = bytes(10, 1);
  expect_error(LFD_E_IO, "it is a directory; lfd saves replace regular files only",
               [&] { write_file_atomic(dir.file("d"), data.data(), data.size()); });
  EXPECT_EQ(list_dir(dir.path()), std::vector<std::string>{"d"});
}

TEST(AtomicFile, BadArguments) {
  expect_error(LFD_E_INVALID_ARGUMENT, "empty", [] { write_file_atomic("", "x", 1); });
  expect_error(LFD_E_INVALID_ARGUMENT, "directory", [] { write_file_atomic("/tmp/", "x", 1); });
  expect_error(LFD_E_INVALID_ARGUMENT, "NULL", [] { write_file_atomic("/tmp/x", nullptr, 1); });
}

TEST(AtomicFile, ReadErrors) {
  TempDir dir;
  expect_error(LFD_E_IO, "cannot open '" + dir.file("missing") + "': No such file",
               [&] { read_file(dir.file("missing")); });
  expect_error(LFD_E_IO, "not a regular file", [&] { read_file(dir.path()); });
  expect_error(LFD_E_INVALID_ARGUMENT, "empty", [] { read_file(""); });
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

mode_t lmode(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 ? st.st_mode : 0;
}

// Issue 18, finding 2: a FIFO without a writer is refused at once, not waited on
// (before, open() blocked forever; ctest's timeout would fail this test).
TEST(AtomicFile, ReadRefusesAFifoWithoutWaiting) {
  TempDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  expect_error(LFD_E_IO, "a FIFO, not a regular file", [&] { read_file(fifo); });
}

// Finding 3: a save never replaces what is not a regular file.
TEST(AtomicFile, SaveRefusesFifosSocketsAndDirectoriesAndLeavesThem) {
  TempDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  expect_error(LFD_E_IO, "it is a FIFO; lfd saves replace regular files only",
               [&] { write_file_atomic(fifo, "x", 1); });
  EXPECT_TRUE(S_ISFIFO(lmode(fifo)));

  const std::string sock = dir.file("sock");
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(sock.size(), sizeof addr.sun_path);
  std::memcpy(addr.sun_path, sock.c_str(), sock.size() + 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0) << std::strerror(errno);
  expect_error(LFD_E_IO, "it is a socket", [&] { write_file_atomic(sock, "x", 1); });
  EXPECT_TRUE(S_ISSOCK(lmode(sock)));
  ::close(fd);

  const std::string sub = dir.file("sub");
  ASSERT_EQ(mkdir(sub.c_str(), 0700), 0);
  expect_error(LFD_E_IO, "it is a directory", [&] { write_file_atomic(sub, "x", 1); });
  EXPECT_TRUE(S_ISDIR(lmode(sub)));
  // Nothing was left behind: no temporaries beside them.
  EXPECT_EQ(list_dir(dir.path()).size(), 3u);
}

// A symbolic link is written through: its target gets the new bytes, the link stays.
TEST(AtomicFile, SaveWritesThroughASymlinkToItsTarget) {
  TempDir dir;
  const std::string target = dir.file("target.bin");
  const std::string link = dir.file("link.bin");
  write_file_atomic(target, "old", 3);
  ASSERT_EQ(symlink("target.bin", link.c_str()), 0);
  write_file_atomic(link, "new!", 4);
  EXPECT_TRUE(S_ISLNK(lmode(link)));
  EXPECT_EQ(slurp(target), "new!");
  // A link to a link: the final target.
  const std::string link2 = dir.file("link2.bin");
  ASSERT_EQ(symlink(link.c_str(), link2.c_str()), 0);
  write_file_atomic(link2, "newer", 5);
  EXPECT_TRUE(S_ISLNK(lmode(link2)));
  EXPECT_TRUE(S_ISLNK(lmode(link)));
  EXPECT_EQ(slurp(target), "newer");
  // A dangling link is refused and kept.
  const std::string dangling = dir.file("dangling.bin");
  ASSERT_EQ(symlink("missing.bin", dangling.c_str()), 0);
  expect_error(LFD_E_IO, "symbolic link whose target cannot be resolved",
               [&] { write_file_atomic(dangling, "x", 1); });
  EXPECT_TRUE(S_ISLNK(lmode(dangling)));
  EXPECT_EQ(list_dir(dir.path()).size(), 4u);
}

TEST(AtomicFile, ReadRefusesFilesAbove2GiB) {
  TempDir dir;
  const std::string path = dir.file("huge.bin");
  // A sparse file: no disk space is used.
  ASSERT_EQ(truncate(path.c_str(), 0), -1);
  { std::ofstream(path.c_str()).put('x'); }
  ASSERT_EQ(truncate(path.c_str(), static_cast<off_t>(kMaxFileBytes + 1)), 0);
  expect_error(LFD_E_FORMAT, "at most", [&] { read_file(path); });
}

}  // namespace
}  // namespace lfd
