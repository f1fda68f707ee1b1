// lfd_config_*.
#include <memory>

#include "capi/boundary.h"
#include "core/config.h"

using namespace lfd;
using namespace lfd::capi;

extern "C" {

LFD_API lfd_status lfd_config_create(lfd_config** out) {
  return guard("lfd_config_create", [&] {
    require_arg(out, "out");
    // Owned until registered: a registration that fails (out of memory) frees it.
    auto c = std::make_unique<Config>();
    *out = reinterpret_cast<lfd_config*>(register_typed(Kind::kConfig, c.get()));
    c.release();
  });
}

LFD_API lfd_status lfd_config_set(lfd_config* cfg, const char* key, const char* value) {
  return guard("lfd_config_set", [&] {
    auto h = lookup<Config>(cfg, Kind::kConfig, Access::kExclusive, "cfg");
    require_arg(key, "key");
    require_arg(value, "value");
    if (!valid_config_key(key))
      fail(LFD_E_INVALID_ARGUMENT,
           "key '%s' is not valid; keys are 1..64 characters of [a-z0-9_.]", key);
    if (std::strlen(value) > 4096)
      fail(LFD_E_INVALID_ARGUMENT, "value of '%s' has %zu bytes; the limit is 4096", key,
           std::strlen(value));
    (*h)[key] = value;
  });
}

namespace {

lfd_status config_value(const char* fn, const lfd_config* cfg, const char* key, char* buf,
                        size_t capacity, size_t* length_out, BufferProtocol protocol) {
  return guard(fn, [&] {
    auto h = lookup<Config>(cfg, Kind::kConfig, Access::kShared, "cfg");
    require_arg(key, "key");
    auto it = h->find(key);
    if (it == h->end()) fail(LFD_E_NOT_FOUND, "key '%s' is not set", key);
    copy_string_out(it->second, buf, capacity, length_out, protocol);
  });
}

}  // namespace

LFD_API lfd_status lfd_config_get(const lfd_config* cfg, const char* key, char* buf,
                                  size_t capacity, size_t* length_out) {
  return config_value("lfd_config_get", cfg, key, buf, capacity, length_out,
                      BufferProtocol::kLegacy);
}

LFD_API lfd_status lfd_config_value(const lfd_config* cfg, const char* key, char* buf,
                                    size_t capacity, size_t* length_out) {
  return config_value("lfd_config_value", cfg, key, buf, capacity, length_out,
                      BufferProtocol::kSince1_2);
}

LFD_API lfd_status lfd_config_parse(lfd_config* cfg, const char* text) {
  return guard("lfd_config_parse", [&] {
    auto h = lookup<Config>(cfg, Kind::kConfig, Access::kExclusive, "cfg");
    require_arg(text, "text");
    parse_config_text(text, *h);
  });
}

LFD_API lfd_status lfd_config_key(const lfd_config* cfg, uint32_t index, char* buf,
                                  size_t capacity, size_t* length_out) {
  return guard("lfd_config_key", [&] {
    auto h = lookup<Config>(cfg, Kind::kConfig, Access::kShared, "cfg");
    copy_string_out(nth_key(*h, index), buf, capacity, length_out, BufferProtocol::kLegacy);
  });
}

LFD_API lfd_status lfd_config_key_at(const lfd_config* cfg, uint32_t index, char* buf,
                                     size_t capacity, size_t* length_out) {
  return guard("lfd_config_key_at", [&] {
    auto h = lookup<Config>(cfg, Kind::kConfig, Access::kShared, "cfg");
    copy_string_out(key_at(*h, index), buf, capacity, length_out);
  });
}

LFD_API lfd_status lfd_config_destroy(lfd_config* cfg) {
  return guard("lfd_config_destroy", [&] {
    destroy(reinterpret_cast<uintptr_t>(cfg), Kind::kConfig, "cfg");
  });
}

}  // extern "C"
