// lfd_policy_*: needs only sdk/policy and sdk/data, and is all of
// liblfd_runtime's policy calls.
#include <cstdio>

#include "capi/policy_object.h"
#include "data/policy_io.h"
#include "nn/activation.h"

using namespace lfd;
using namespace lfd::capi;

namespace lfd::capi {
lfd_policy* wrap_policy(PolicySnapshot snap) {
  std::unique_ptr<PolicyObject> o(new PolicyObject{std::make_unique<Policy>(std::move(snap))});
  lfd_policy* h = reinterpret_cast<lfd_policy*>(register_typed(Kind::kPolicy, o.get()));
  o.release();
  return h;
}
}  // namespace lfd::capi

namespace {
// A JSON string's body: quotes, backslashes and control bytes escaped (a
// loaded file's network names are whatever the file says).
std::string json_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

Handle<PolicyObject> policy_ro(const lfd_policy* p) {
  return lookup<PolicyObject>(p, Kind::kPolicy, Access::kShared, "policy");
}

lfd_status policy_metadata(const char* fn, const lfd_policy* policy, const char* key, char* buf,
                           size_t capacity, size_t* length_out, BufferProtocol protocol) {
  return guard(fn, [&] {
    auto h = policy_ro(policy);
    require_arg(key, "key");
    const auto& md = h->policy->snapshot().metadata;
    auto it = md.find(key);
    if (it == md.end()) fail(LFD_E_NOT_FOUND, "policy metadata key '%s' is not set", key);
    copy_string_out(it->second, buf, capacity, length_out, protocol);
  });
}
}  // namespace

extern "C" {

LFD_API lfd_status lfd_policy_load(const char* path, lfd_policy** out) {
  return guard("lfd_policy_load", [&] {
    require_arg(path, "path");
    require_arg(out, "out");
    *out = wrap_policy(load_policy(path));
  });
}

LFD_API lfd_status lfd_policy_load_memory(const void* bytes, size_t size, lfd_policy** out) {
  return guard("lfd_policy_load_memory", [&] {
    require_arg(bytes, "bytes");
    require_arg(out, "out");
    *out = wrap_policy(parse_policy(static_cast<const uint8_t*>(bytes), size));
  });
}

LFD_API lfd_status lfd_policy_save(const lfd_policy* policy, const char* path) {
  return guard("lfd_policy_save", [&] {
    auto h = policy_ro(policy);
    require_arg(path, "path");
    save_policy(h->policy->snapshot(), path);
  });
}

LFD_API lfd_status lfd_policy_save_memory(const lfd_policy* policy, void* buf, size_t capacity,
                                          size_t* size_out) {
  return guard("lfd_policy_save_memory", [&] {
    auto h = policy_ro(policy);
    require_arg(size_out, "size_out");
    const std::vector<uint8_t> bytes = serialize_policy(h->policy->snapshot());
    if (bytes.size() > capacity || !buf) {
      *size_out = bytes.size();
      fail(LFD_E_INVALID_ARGUMENT, "buffer of %zu bytes is too small; the policy needs %zu",
           capacity, bytes.size());
    }
    std::memcpy(buf, bytes.data(), bytes.size());
    *size_out = bytes.size();
  });
}

LFD_API lfd_status lfd_policy_serialize(const lfd_policy* policy, void* buf, size_t capacity,
                                        size_t* size_out) {
  return guard("lfd_policy_serialize", [&] {
    auto h = policy_ro(policy);
    require_arg(size_out, "size_out");
    const std::vector<uint8_t> bytes = serialize_policy(h->policy->snapshot());
    copy_bytes_out(bytes.data(), bytes.size(), false, buf, capacity, size_out,
                   BufferProtocol::kSince1_2);
  });
}

LFD_API lfd_status lfd_policy_act(const lfd_policy* policy, const float* obs, float* act_out) {
  return guard("lfd_policy_act", [&] {
    auto h = policy_ro(policy);
    require_arg(obs, "obs");
    require_arg(act_out, "act_out");
    const Policy& p = *h->policy;
    float tmp[64];
    if (p.act_dim() <= 64) {
      p.act(obs, tmp);
      std::memcpy(act_out, tmp, p.act_dim() * sizeof(float));
    } else {
      std::vector<float> big(p.act_dim());
      p.act(obs, big.data());
      std::memcpy(act_out, big.data(), big.size() * sizeof(float));
    }
  });
}

LFD_API lfd_status lfd_policy_act_batch(const lfd_policy* policy, uint32_t n, const float* obs,
                                        float* act_out) {
  return guard("lfd_policy_act_batch", [&] {
    auto h = policy_ro(policy);
    if (n == 0) return;
    require_arg(obs, "obs");
    require_arg(act_out, "act_out");
    // act_batch checks every observation before writing any action.
    h->policy->act_batch(n, obs, act_out);
  });
}

LFD_API lfd_status lfd_policy_info(const lfd_policy* policy, struct lfd_policy_info* out) {
  return guard("lfd_policy_info", [&] {
    auto h = policy_ro(policy);
    require_out(out, "out");
    const PolicySnapshot& s = h->policy->snapshot();
    struct lfd_policy_info r {};
    r.obs_dim = s.obs_dim;
    r.act_dim = s.act_space.dim;
    r.action_kind = s.act_space.kind;
    r.n_actions = s.act_space.n;
    r.act_kind = s.act_kind;
    r.num_networks = static_cast<uint32_t>(s.networks.size());
    for (const auto& n : s.networks) r.num_parameters += n.num_parameters();
    std::snprintf(r.algorithm, sizeof r.algorithm, "%s", s.algorithm.c_str());
    write_out(out, r);
  });
}

LFD_API lfd_status lfd_policy_get_metadata(const lfd_policy* policy, const char* key, char* buf,
                                           size_t capacity, size_t* length_out) {
  return policy_metadata("lfd_policy_get_metadata", policy, key, buf, capacity, length_out,
                         BufferProtocol::kLegacy);
}

LFD_API lfd_status lfd_policy_metadata(const lfd_policy* policy, const char* key, char* buf,
                                       size_t capacity, size_t* length_out) {
  return policy_metadata("lfd_policy_metadata", policy, key, buf, capacity, length_out,
                         BufferProtocol::kSince1_2);
}

LFD_API lfd_status lfd_policy_metadata_key(const lfd_policy* policy, uint32_t index, char* buf,
                                           size_t capacity, size_t* length_out) {
  return guard("lfd_policy_metadata_key", [&] {
    auto h = policy_ro(policy);
    copy_string_out(nth_key(h->policy->snapshot().metadata, index), buf, capacity, length_out,
                    BufferProtocol::kLegacy);
  });
}

LFD_API lfd_status lfd_policy_metadata_key_at(const lfd_policy* policy, uint32_t index,
                                              char* buf, size_t capacity, size_t* length_out) {
  return guard("lfd_policy_metadata_key_at", [&] {
    auto h = policy_ro(policy);
    copy_string_out(key_at(h->policy->snapshot().metadata, index), buf, capacity, length_out);
  });
}

LFD_API lfd_status lfd_policy_networks_json(const lfd_policy* policy, char* buf,
                                            size_t capacity, size_t* length_out) {
  return guard("lfd_policy_networks_json", [&] {
    auto h = policy_ro(policy);
    std::string j = "[";
    for (const NetworkData& n : h->policy->snapshot().networks) {
      if (j.size() > 1) j += ',';
      j += "{\"name\":\"" + json_escape(n.name) + "\",\"widths\":[" +
           std::to_string(n.input_dim());
      std::string acts;
      bool ln = false;
      for (const LayerData& l : n.layers) {
        j += "," + std::to_string(l.out);
        acts += std::string(acts.empty() ? "" : ",") + "\"" + nn::activation_name(l.activation) + "\"";
        ln = ln || l.layer_norm;
      }
      j += "],\"activations\":[" + acts + "],\"layer_norm\":" + (ln ? "true" : "false") +
           ",\"parameters\":" + std::to_string(n.num_parameters()) + "}";
    }
    j += "]";
    copy_string_out(j, buf, capacity, length_out);
  });
}

LFD_API lfd_status lfd_policy_destroy(lfd_policy* policy) {
  return guard("lfd_policy_destroy", [&] {
    destroy(reinterpret_cast<uintptr_t>(policy), Kind::kPolicy, "policy");
  });
}

}  // extern "C"
