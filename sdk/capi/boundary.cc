#include "capi/boundary.h"

#include "core/thread_error.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace lfd::capi {
namespace {

std::mutex g_log_mutex;
lfd_log_fn g_log_fn = nullptr;
void* g_log_user = nullptr;
std::atomic<int32_t> g_log_level{-1};

}  // namespace

lfd_status set_error(lfd_status code, const char* message) noexcept {
  set_thread_error(message);
  return code;
}

lfd_status set_error_in(const char* fn, lfd_status code, const char* message) noexcept {
  char text[1024];
  std::snprintf(text, sizeof text, "%s: %s", fn ? fn : "lfd", message ? message : "");
  set_thread_error(text);
  return code;
}

void clear_error() noexcept { clear_thread_error(); }

const char* last_error() noexcept { return thread_error(); }

void log(int32_t level, const std::string& message) noexcept {
  if (level > g_log_level.load(std::memory_order_relaxed)) return;
  std::lock_guard<std::mutex> lock(g_log_mutex);
  if (g_log_fn) g_log_fn(level, message.c_str(), g_log_user);
}

void copy_bytes_out(const void* data, size_t n, bool nul, void* buf, size_t capacity,
                    size_t* size_out, BufferProtocol protocol) {
  if (!buf && capacity != 0) fail(LFD_E_INVALID_ARGUMENT, "argument 'buf' is NULL");
  const size_t need = n + (nul ? 1 : 0);
  if (size_out) *size_out = n;
  if (!buf && protocol == BufferProtocol::kSince1_2) return;  // a query of the size
  if (need > capacity || !buf)
    fail(protocol == BufferProtocol::kSince1_2 ? LFD_E_BUFFER_TOO_SMALL : LFD_E_INVALID_ARGUMENT,
         "buffer of %zu bytes is too small; %zu are needed", capacity, need);
  if (n) std::memcpy(buf, data, n);
  if (nul) static_cast<char*>(buf)[n] = '\0';
}

void copy_field_out(const std::vector<ObsField>& fields, uint32_t index, const std::string& owner,
                    char* name_out, uint32_t* offset_out, uint32_t* size_out) {
  if (index >= fields.size())
    fail(LFD_E_INVALID_ARGUMENT, "index is %u; %s has %zu fields", index, owner.c_str(),
         fields.size());
  if (name_out) std::snprintf(name_out, LFD_NAME_MAX, "%s", fields[index].name.c_str());
  if (offset_out) *offset_out = fields[index].offset;
  if (size_out) *size_out = fields[index].size;
}

void copy_field_at(const std::vector<ObsField>& fields, uint32_t index, char* name,
                   size_t capacity, size_t* length_out, uint32_t* offset_out, uint32_t* size_out) {
  require_list_index(index, fields.size());
  const ObsField& f = fields[index];
  copy_string_out(f.name, name, capacity, length_out);
  if (offset_out) *offset_out = f.offset;
  if (size_out) *size_out = f.size;
}

lfd_status set_log_callback(lfd_log_fn fn, int32_t max_level, void* user) noexcept {
  std::lock_guard<std::mutex> lock(g_log_mutex);
  g_log_fn = fn;
  g_log_user = user;
  g_log_level.store(fn ? max_level : -1, std::memory_order_relaxed);
  return LFD_OK;
}

}  // namespace lfd::capi
