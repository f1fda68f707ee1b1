// Whole-file writes that either fully replace the target or leave it as it
// was, and whole-file reads with bounded size.
#ifndef LFD_SDK_DATA_ATOMIC_FILE_H_
#define LFD_SDK_DATA_ATOMIC_FILE_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lfd {

// Largest file read_file accepts: one envelope header plus the largest
// FlatBuffer (a bigger dataset is split into shards).
constexpr uint64_t kMaxFileBytes = (uint64_t{1} << 31) + 30;

// Writes `size` bytes to `path` atomically: a uniquely named temporary file
// in the same directory, write all, fsync, rename over `path`, fsync of the
// directory. On any failure the temporary file is removed, `path` is left
// byte-identical (or absent, if it was) and LFD_E_IO is thrown with the path
// and strerror. After a successful rename, temporaries of the same target
// that killed saves left (their process gone, older than 10 minutes) are
// removed.
void write_file_atomic(const std::string& path, const void* data, size_t size);

// Reads a whole regular file. LFD_E_IO (with path and strerror) when it cannot
// be read, LFD_E_FORMAT when it is larger than kMaxFileBytes.
std::vector<uint8_t> read_file(const std::string& path);

namespace testing {
// Test hook: after `fail_after_bytes` bytes have been written to the
// temporary file, writes fail with errno `err` (e.g. ENOSPC). A negative
// value switches the fault off. Process-wide; not for production use.
void set_write_fault(int64_t fail_after_bytes, int err);

// Test hooks for I/O-failure injection (process-wide; not for production):
// the next call of `step` fails with errno `err` once. EINTR is a signal
// that interrupted the call: write, read and fsync are retried. With short
// I/O on, every write and read moves at most `short_bytes` bytes per call
// (as a pipe or a network file system may), which must change nothing.
enum class IoStep { kOpenTemp, kWrite, kFsync, kClose, kRename, kDirFsync, kOpenRead, kRead };
void set_io_fault(IoStep step, int err);
void set_short_io(size_t short_bytes);  // 0: off
void clear_io_faults();
}  // namespace testing

}  // namespace lfd

#endif  // LFD_SDK_DATA_ATOMIC_FILE_H_
