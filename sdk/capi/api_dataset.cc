// lfd_dataset_*.
// The env spec calls are experimental (lfd.h).
#define LFD_EXPERIMENTAL_API

#include <cmath>
#include <cstring>

#include "capi/objects.h"
#include "data/dataset_io.h"

using namespace lfd;
using namespace lfd::capi;

namespace lfd::capi {
Config config_of(const lfd_config* cfg) {
  if (!cfg) return Config();
  auto h = lookup<Config>(cfg, Kind::kConfig, Access::kShared, "cfg");
  return *h;
}
}  // namespace lfd::capi

namespace {

constexpr uint32_t kMaxDim = 65536;

Handle<Dataset> dataset_rw(lfd_dataset* ds) {
  return lookup<Dataset>(ds, Kind::kDataset, Access::kExclusive, "ds");
}
Handle<Dataset> dataset_ro(const lfd_dataset* ds, const char* arg = "ds") {
  return lookup<Dataset>(ds, Kind::kDataset, Access::kShared, arg);
}

lfd_status dataset_metadata(const char* fn, const lfd_dataset* ds, const char* key, char* buf,
                            size_t capacity, size_t* length_out, BufferProtocol protocol) {
  return guard(fn, [&] {
    auto h = dataset_ro(ds);
    require_arg(key, "key");
    auto it = h->metadata().find(key);
    if (it == h->metadata().end()) fail(LFD_E_NOT_FOUND, "metadata key '%s' is not set", key);
    copy_string_out(it->second, buf, capacity, length_out, protocol);
  });
}

lfd_level_info level_info_of(const LevelStats& s) {
  lfd_level_info r{};
  r.level = s.level;
  r.episodes = s.episodes;
  r.steps = s.steps;
  r.mean_return = s.mean_return;
  r.std_return = s.std_return;
  r.success_rate = s.success_rate;
  r.mean_length = s.mean_length;
  return r;
}

lfd_episode_info episode_info_of(const Episode& ep) {
  lfd_episode_info r{};
  r.quality_level = ep.quality_level;
  r.steps = ep.steps();
  r.end_flags = ep.end_flags;
  r.episode_return = ep.episode_return();
  return r;
}

lfd_dataset* wrap(Dataset* d) {
  return reinterpret_cast<lfd_dataset*>(register_typed(Kind::kDataset, d));
}

// Bounds given as two arrays of n floats, or both NULL (unbounded).
void read_bounds(const float* low, const float* high, uint32_t n, std::vector<float>* lo,
                 std::vector<float>* hi) {
  if ((low == nullptr) != (high == nullptr))
    fail(LFD_E_INVALID_ARGUMENT, "give both 'low' and 'high', or neither (unbounded)");
  if (!low) return;
  lo->assign(low, low + n);
  hi->assign(high, high + n);
}

// n bounds out, -inf / +inf where none are known.
void write_bounds(const std::vector<float>& lo, const std::vector<float>& hi, uint32_t n,
                  float* low_out, float* high_out) {
  require_arg(low_out, "low_out");
  require_arg(high_out, "high_out");
  for (uint32_t i = 0; i < n; ++i) {
    low_out[i] = lo.size() == n ? lo[i] : -INFINITY;
    high_out[i] = hi.size() == n ? hi[i] : INFINITY;
  }
}

}  // namespace

extern "C" {

LFD_API lfd_status lfd_dataset_create(uint32_t obs_dim, uint32_t act_dim, lfd_dataset** out) {
  return guard("lfd_dataset_create", [&] {
    require_arg(out, "out");
    if (obs_dim == 0 || obs_dim > kMaxDim)
      fail(LFD_E_INVALID_ARGUMENT, "obs_dim is %u; expected 1..%u", obs_dim, kMaxDim);
    if (act_dim == 0 || act_dim > kMaxDim)
      fail(LFD_E_INVALID_ARGUMENT, "act_dim is %u; expected 1..%u", act_dim, kMaxDim);
    std::unique_ptr<Dataset> d(new Dataset(obs_dim, ActionSpace::box(act_dim)));
    *out = wrap(d.get());
    d.release();
  });
}

LFD_API lfd_status lfd_dataset_create_discrete(uint32_t obs_dim, uint32_t n_actions,
                                               lfd_dataset** out) {
  return guard("lfd_dataset_create_discrete", [&] {
    require_arg(out, "out");
    if (obs_dim == 0 || obs_dim > kMaxDim)
      fail(LFD_E_INVALID_ARGUMENT, "obs_dim is %u; expected 1..%u", obs_dim, kMaxDim);
    if (n_actions < 2 || n_actions > kMaxDim)
      fail(LFD_E_INVALID_ARGUMENT, "n_actions is %u; expected 2..%u", n_actions, kMaxDim);
    std::unique_ptr<Dataset> d(new Dataset(obs_dim, ActionSpace::discrete(n_actions)));
    *out = wrap(d.get());
    d.release();
  });
}

LFD_API lfd_status lfd_dataset_create_for_env(const lfd_env* env, lfd_dataset** out) {
  return guard("lfd_dataset_create_for_env", [&] {
    require_arg(out, "out");
    auto e = lookup<EnvObject>(env, Kind::kEnv, Access::kShared, "env");
    const EnvSpec& spec = e->env->spec();
    std::unique_ptr<Dataset> d(new Dataset(spec.obs_dim, spec.act_space));
    d->fields() = spec.fields;
    d->set_env(spec.name);
    *out = wrap(d.get());
    d.release();
  });
}

LFD_API lfd_status lfd_dataset_set_action_bounds(lfd_dataset* ds, const float* low,
                                                 const float* high) {
  return guard("lfd_dataset_set_action_bounds", [&] {
    auto h = dataset_rw(ds);
    std::vector<float> lo, hi;
    read_bounds(low, high, h->act_dim(), &lo, &hi);
    h->set_action_bounds(std::move(lo), std::move(hi));
  });
}

LFD_API lfd_status lfd_dataset_action_bounds(const lfd_dataset* ds, float* low_out,
                                             float* high_out) {
  return guard("lfd_dataset_action_bounds", [&] {
    auto h = dataset_ro(ds);
    const ActionSpace& as = h->action_space();
    if (as.is_discrete())
      fail(LFD_E_UNSUPPORTED, "the dataset holds %s actions, which have no bounds",
           as.describe().c_str());
    write_bounds(as.low, as.high, as.dim, low_out, high_out);
  });
}

LFD_API lfd_status lfd_dataset_set_observation_bounds(lfd_dataset* ds, const float* low,
                                                      const float* high) {
  return guard("lfd_dataset_set_observation_bounds", [&] {
    auto h = dataset_rw(ds);
    std::vector<float> lo, hi;
    read_bounds(low, high, h->obs_dim(), &lo, &hi);
    h->set_observation_bounds(std::move(lo), std::move(hi));
  });
}

LFD_API lfd_status lfd_dataset_observation_bounds(const lfd_dataset* ds, float* low_out,
                                                  float* high_out) {
  return guard("lfd_dataset_observation_bounds", [&] {
    auto h = dataset_ro(ds);
    write_bounds(h->obs_low(), h->obs_high(), h->obs_dim(), low_out, high_out);
  });
}

LFD_API lfd_status lfd_dataset_set_env_spec(lfd_dataset* ds, const char* spec) {
  return guard("lfd_dataset_set_env_spec", [&] {
    auto h = dataset_rw(ds);
    require_arg(spec, "spec");
    if (std::strlen(spec) > 4096)
      fail(LFD_E_INVALID_ARGUMENT, "spec has %zu bytes; at most 4096", std::strlen(spec));
    h->set_env(spec);
  });
}

LFD_API lfd_status lfd_dataset_env_spec(const lfd_dataset* ds, char* buf, size_t capacity,
                                        size_t* length_out) {
  return guard("lfd_dataset_env_spec", [&] {
    auto h = dataset_ro(ds);
    copy_string_out(h->env(), buf, capacity, length_out);
  });
}

LFD_API lfd_status lfd_dataset_add_episode(lfd_dataset* ds, int32_t quality_level,
                                           uint32_t steps, const float* obs, const float* act,
                                           const float* rewards, const float* final_obs,
                                           uint32_t end_flags) {
  return guard("lfd_dataset_add_episode", [&] {
    auto h = dataset_rw(ds);
    if (h->has_open_episode())
      fail(LFD_E_STATE, "an episode is open; end or discard it before adding a whole one");
    if (steps == 0) fail(LFD_E_INVALID_ARGUMENT, "steps is 0; an episode has at least one step");
    require_arg(obs, "obs");
    require_arg(act, "act");
    const size_t od = h->obs_dim(), ad = h->action_space().dim;
    Episode ep;
    ep.quality_level = quality_level;
    ep.end_flags = end_flags;
    ep.obs.reserve((size_t{steps} + 1) * od);
    ep.obs.assign(obs, obs + (final_obs ? size_t{steps} : size_t{steps} + 1) * od);
    if (final_obs) ep.obs.insert(ep.obs.end(), final_obs, final_obs + od);
    ep.act.assign(act, act + size_t{steps} * ad);
    if (rewards)
      ep.rew.assign(rewards, rewards + steps);
    else
      ep.rew.assign(steps, 0.0f);
    h->add_episode(std::move(ep));
  });
}

LFD_API lfd_status lfd_dataset_set_field(lfd_dataset* ds, const char* name, uint32_t offset,
                                         uint32_t size) {
  return guard("lfd_dataset_set_field", [&] {
    auto h = dataset_rw(ds);
    require_arg(name, "name");
    std::vector<ObsField> fields = h->fields();
    fields.push_back(ObsField{name, offset, size});
    validate_fields(fields, h->obs_dim());
    h->fields() = std::move(fields);
  });
}

LFD_API lfd_status lfd_dataset_set_metadata(lfd_dataset* ds, const char* key, const char* value) {
  return guard("lfd_dataset_set_metadata", [&] {
    auto h = dataset_rw(ds);
    require_arg(key, "key");
    require_arg(value, "value");
    if (!*key || std::strlen(key) > 256)
      fail(LFD_E_INVALID_ARGUMENT, "metadata key must have 1..256 bytes");
    if (std::strlen(value) > (1u << 20))
      fail(LFD_E_INVALID_ARGUMENT, "metadata value of '%s' exceeds 1 MiB", key);
    h->metadata()[key] = value;
  });
}

LFD_API lfd_status lfd_dataset_get_metadata(const lfd_dataset* ds, const char* key, char* buf,
                                            size_t capacity, size_t* length_out) {
  return dataset_metadata("lfd_dataset_get_metadata", ds, key, buf, capacity, length_out,
                          BufferProtocol::kLegacy);
}

LFD_API lfd_status lfd_dataset_metadata(const lfd_dataset* ds, const char* key, char* buf,
                                        size_t capacity, size_t* length_out) {
  return dataset_metadata("lfd_dataset_metadata", ds, key, buf, capacity, length_out,
                          BufferProtocol::kSince1_2);
}

LFD_API lfd_status lfd_dataset_field(const lfd_dataset* ds, uint32_t index, char* name_out,
                                     uint32_t* offset_out, uint32_t* size_out) {
  return guard("lfd_dataset_field", [&] {
    auto h = dataset_ro(ds);
    copy_field_out(h->fields(), index, "the dataset", name_out, offset_out, size_out);
  });
}

LFD_API lfd_status lfd_dataset_metadata_key(const lfd_dataset* ds, uint32_t index, char* buf,
                                            size_t capacity, size_t* length_out) {
  return guard("lfd_dataset_metadata_key", [&] {
    auto h = dataset_ro(ds);
    copy_string_out(nth_key(h->metadata(), index), buf, capacity, length_out,
                    BufferProtocol::kLegacy);
  });
}

LFD_API lfd_status lfd_dataset_metadata_key_at(const lfd_dataset* ds, uint32_t index, char* buf,
                                               size_t capacity, size_t* length_out) {
  return guard("lfd_dataset_metadata_key_at", [&] {
    auto h = dataset_ro(ds);
    copy_string_out(key_at(h->metadata(), index), buf, capacity, length_out);
  });
}

LFD_API lfd_status lfd_dataset_field_at(const lfd_dataset* ds, uint32_t index, char* name,
                                        size_t capacity, size_t* length_out,
                                        uint32_t* offset_out, uint32_t* size_out) {
  return guard("lfd_dataset_field_at", [&] {
    auto h = dataset_ro(ds);
    copy_field_at(h->fields(), index, name, capacity, length_out, offset_out, size_out);
  });
}

LFD_API lfd_status lfd_dataset_begin_episode(lfd_dataset* ds, int32_t quality_level) {
  return guard("lfd_dataset_begin_episode", [&] { dataset_rw(ds)->begin_episode(quality_level); });
}

LFD_API lfd_status lfd_dataset_add_step(lfd_dataset* ds, const float* obs, const float* act,
                                        float reward) {
  return guard("lfd_dataset_add_step", [&] {
    auto h = dataset_rw(ds);
    require_arg(obs, "obs");
    require_arg(act, "act");
    h->add_step(obs, act, reward);
  });
}

LFD_API lfd_status lfd_dataset_end_episode(lfd_dataset* ds, const float* final_obs,
                                           uint32_t end_flags) {
  return guard("lfd_dataset_end_episode", [&] {
    auto h = dataset_rw(ds);
    require_arg(final_obs, "final_obs");
    h->end_episode(final_obs, end_flags);
  });
}

LFD_API lfd_status lfd_dataset_discard_episode(lfd_dataset* ds) {
  return guard("lfd_dataset_discard_episode", [&] { dataset_rw(ds)->discard_episode(); });
}

LFD_API lfd_status lfd_dataset_append(lfd_dataset* dst, const lfd_dataset* src) {
  return guard("lfd_dataset_append", [&] {
    if (static_cast<const void*>(dst) == static_cast<const void*>(src))
      fail(LFD_E_INVALID_ARGUMENT, "dst and src are the same dataset");
    auto d = lookup<Dataset>(dst, Kind::kDataset, Access::kExclusive, "dst");
    auto s = dataset_ro(src, "src");
    if (d->has_open_episode())
      fail(LFD_E_STATE, "dst has an open episode; end or discard it first");
    if (d->obs_dim() != s->obs_dim())
      fail(LFD_E_DIMENSION, "src has %u observation values, dst has %u", s->obs_dim(),
           d->obs_dim());
    if (!d->action_space().compatible(s->action_space()))
      fail(LFD_E_DIMENSION, "src holds %s actions, dst holds %s",
           s->action_space().describe().c_str(), d->action_space().describe().c_str());
    Dataset copy = *d;  // all or nothing
    for (const Episode& ep : s->episodes()) copy.add_episode(ep);
    *d = std::move(copy);
  });
}

LFD_API lfd_status lfd_dataset_save(const lfd_dataset* ds, const char* path) {
  return guard("lfd_dataset_save", [&] {
    auto h = dataset_ro(ds);
    require_arg(path, "path");
    save_dataset(*h, path);
  });
}

LFD_API lfd_status lfd_dataset_load(const char* path, lfd_dataset** out) {
  return guard("lfd_dataset_load", [&] {
    require_arg(path, "path");
    require_arg(out, "out");
    std::unique_ptr<Dataset> d(new Dataset(load_dataset(path)));
    *out = wrap(d.get());
    d.release();
  });
}

LFD_API lfd_status lfd_dataset_load_memory(const void* bytes, size_t size, lfd_dataset** out) {
  return guard("lfd_dataset_load_memory", [&] {
    require_arg(bytes, "bytes");
    require_arg(out, "out");
    std::unique_ptr<Dataset> d(
        new Dataset(parse_dataset(static_cast<const uint8_t*>(bytes), size)));
    *out = wrap(d.get());
    d.release();
  });
}

LFD_API lfd_status lfd_dataset_info(const lfd_dataset* ds, struct lfd_dataset_info* out) {
  return guard("lfd_dataset_info", [&] {
    auto h = dataset_ro(ds);
    require_out(out, "out");
    struct lfd_dataset_info r {};
    r.obs_dim = h->obs_dim();
    r.act_dim = h->act_dim();
    r.action_kind = h->action_space().kind;
    r.n_actions = h->action_space().n;
    const auto stats = h->level_stats();
    r.num_levels = static_cast<uint32_t>(stats.size());
    r.episodes = h->episodes().size();
    r.steps = h->total_steps();
    r.num_fields = static_cast<uint32_t>(h->fields().size());
    r.open_episode = h->has_open_episode() ? 1 : 0;
    const LevelStats all = h->summary();
    r.mean_return = all.mean_return;
    r.success_rate = all.success_rate;
    write_out(out, r);
  });
}

LFD_API lfd_status lfd_dataset_level_info(const lfd_dataset* ds, uint32_t index,
                                          lfd_level_info* out) {
  return guard("lfd_dataset_level_info", [&] {
    auto h = dataset_ro(ds);
    require_out(out, "out");
    const auto stats = h->level_stats();
    if (index >= stats.size())
      fail(LFD_E_INVALID_ARGUMENT, "index is %u; the dataset has %zu quality levels", index,
           stats.size());
    write_out(out, level_info_of(stats[index]));
  });
}

LFD_API lfd_status lfd_dataset_level_at(const lfd_dataset* ds, uint32_t index,
                                        lfd_level_info* out) {
  return guard("lfd_dataset_level_at", [&] {
    auto h = dataset_ro(ds);
    require_out(out, "out");
    const auto stats = h->level_stats();
    require_list_index(index, stats.size());
    write_out(out, level_info_of(stats[index]));
  });
}

LFD_API lfd_status lfd_dataset_episode_info(const lfd_dataset* ds, uint64_t index,
                                            lfd_episode_info* out) {
  return guard("lfd_dataset_episode_info", [&] {
    auto h = dataset_ro(ds);
    require_out(out, "out");
    if (index >= h->episodes().size())
      fail(LFD_E_INVALID_ARGUMENT, "index is %llu; the dataset has %zu episodes",
           static_cast<unsigned long long>(index), h->episodes().size());
    write_out(out, episode_info_of(h->episodes()[index]));
  });
}

LFD_API lfd_status lfd_dataset_episode_at(const lfd_dataset* ds, uint64_t index,
                                          lfd_episode_info* out) {
  return guard("lfd_dataset_episode_at", [&] {
    auto h = dataset_ro(ds);
    require_out(out, "out");
    require_list_index(index, h->episodes().size());
    write_out(out, episode_info_of(h->episodes()[index]));
  });
}

LFD_API lfd_status lfd_dataset_episode_data(const lfd_dataset* ds, uint64_t index,
                                            float* obs_out, float* act_out, float* reward_out) {
  return guard("lfd_dataset_episode_data", [&] {
    auto h = dataset_ro(ds);
    if (index >= h->episodes().size())
      fail(LFD_E_INVALID_ARGUMENT, "index is %llu; the dataset has %zu episodes",
           static_cast<unsigned long long>(index), h->episodes().size());
    const Episode& ep = h->episodes()[index];
    if (obs_out) std::copy(ep.obs.begin(), ep.obs.end(), obs_out);
    if (act_out) std::copy(ep.act.begin(), ep.act.end(), act_out);
    if (reward_out) std::copy(ep.rew.begin(), ep.rew.end(), reward_out);
  });
}

LFD_API lfd_status lfd_dataset_destroy(lfd_dataset* ds) {
  return guard("lfd_dataset_destroy", [&] {
    destroy(reinterpret_cast<uintptr_t>(ds), Kind::kDataset, "ds");
  });
}

}  // extern "C"
