// Where `lfd eval` sends the frames it renders: a video file encoded by an
// ffmpeg subprocess fed raw RGB frames through a pipe, and/or numbered PNG
// files in a directory (png.h, no ffmpeg needed).
#ifndef LFD_SDK_CLI_VIDEO_H_
#define LFD_SDK_CLI_VIDEO_H_

#include <sys/types.h>

#include <cstdint>
#include <string>

namespace lfd::cli {

// The path of an executable called `name` in $PATH, or "" when none is.
std::string find_on_path(const std::string& name);

// An ffmpeg encoding one video. The file appears at `path` only when
// finish() succeeds: ffmpeg writes a hidden temporary beside it (same
// extension, so ffmpeg picks the same container), renamed at the end.
class VideoWriter {
 public:
  // Starts ffmpeg (-f rawvideo -pix_fmt rgb24 in, the container of path's
  // extension out; yuv420p and even sizes except for .gif). Throws
  // Failure: LFD_E_UNSUPPORTED when ffmpeg is not on PATH, LFD_E_IO when it
  // cannot be started.
  VideoWriter(const std::string& path, uint32_t width, uint32_t height, double fps);
  ~VideoWriter();  // unfinished: stops ffmpeg and removes the temporary
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // One frame: width x height x 3 bytes, rows from the top. LFD_E_IO when
  // ffmpeg has stopped reading (its own message is on stderr).
  void write(const uint8_t* rgb);
  // Ends the input, waits for ffmpeg and moves the file into place.
  // LFD_E_IO when ffmpeg failed.
  void finish();
  uint64_t frames() const { return frames_; }

 private:
  void stop() noexcept;  // closes the pipe and reaps ffmpeg
  std::string path_, temp_;
  size_t frame_bytes_;
  int fd_ = -1;        // ffmpeg's stdin
  pid_t pid_ = -1;
  int status_ = 0;     // waitpid's, after stop()
  uint64_t frames_ = 0;
};

}  // namespace lfd::cli

#endif  // LFD_SDK_CLI_VIDEO_H_
