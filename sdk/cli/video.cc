#include "video.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "handles.h"
#include "table.h"

extern char** environ;

namespace lfd::cli {

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  for (const std::string& dir : split(path ? path : "", ':')) {
    const std::string candidate = dir + "/" + name;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return "";
}

namespace {

std::string extension_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return path.substr(dot);
}

// "dir/.name.partial-PID.ext" beside "dir/name.ext".
std::string temp_path_for(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  return dir + "." + base + ".partial-" + std::to_string(::getpid()) + extension_of(path);
}

}  // namespace

VideoWriter::VideoWriter(const std::string& path, uint32_t width, uint32_t height, double fps)
    : path_(path), temp_(temp_path_for(path)), frame_bytes_(size_t{width} * height * 3) {
  const std::string ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty())
    throw Failure(LFD_E_UNSUPPORTED,
                  "--video needs ffmpeg on PATH to encode '" + path +
                      "' (Debian: apt-get install ffmpeg); --frames DIR writes PNG frames "
                      "without it");
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", fps);
  std::vector<std::string> args = {ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-video_size", size,
                                   "-framerate", rate, "-i", "pipe:0", "-an"};
  if (extension_of(path) != ".gif") {
    // What players expect of H.264 and VP9 (4:2:0 needs even sizes).
    args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p"});
  }
  args.push_back(temp_);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(&a[0]);
  argv.push_back(nullptr);

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw Failure(LFD_E_IO, std::string("cannot make a pipe to ffmpeg: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);  // dup2 clears CLOEXEC on stdin
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  const int rc = posix_spawn(&pid_, ffmpeg.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    pid_ = -1;
    throw Failure(LFD_E_IO, "cannot start " + ffmpeg + ": " + std::strerror(rc));
  }
  fd_ = fds[1];
  // A write to a pipe ffmpeg has closed must fail with EPIPE, not kill lfd.
  ::signal(SIGPIPE, SIG_IGN);
}

VideoWriter::~VideoWriter() {
  if (pid_ != -1) {
    stop();
    ::unlink(temp_.c_str());
  }
}

void VideoWriter::stop() noexcept {
  if (fd_ != -1) ::close(fd_);
  fd_ = -1;
  if (pid_ == -1) return;
  while (::waitpid(pid_, &status_, 0) == -1 && errno == EINTR) {
  }
  pid_ = -1;
}

void VideoWriter::write(const uint8_t* rgb) {
  size_t done = 0;
  while (done < frame_bytes_) {
    const ssize_t n = ::write(fd_, rgb + done, frame_bytes_ - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      stop();
      ::unlink(temp_.c_str());
      throw Failure(LFD_E_IO, "ffmpeg stopped reading frame " + std::to_string(frames_) +
                                  " of '" + path_ + "' (" + std::strerror(err) +
                                  "; ffmpeg's own message is above)");
    }
    done += static_cast<size_t>(n);
  }
  ++frames_;
}

void VideoWriter::finish() {
  stop();
  if (!WIFEXITED(status_) || WEXITSTATUS(status_) != 0) {
    ::unlink(temp_.c_str());
    const std::string how = WIFEXITED(status_)
                                ? "exited with status " + std::to_string(WEXITSTATUS(status_))
                                : "was killed by signal " + std::to_string(WTERMSIG(status_));
    throw Failure(LFD_E_IO, "ffmpeg " + how + " encoding '" + path_ +
                                "' (its own message is above)");
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp_.c_str());
    throw Failure(LFD_E_IO, "cannot move the video to '" + path_ + "': " + std::strerror(err));
  }
}

}  // namespace lfd::cli
