#include "adapter_recorder.h"

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <utility>

#include "adapter_error.h"

namespace lfd_adapter {

namespace {

// A bound as a dataset stores it: the adapters' "no bound" (+-FLT_MAX, as
// MuJoCo's unlimited actuators give) is an infinity there.
float as_bound(float v) {
  if (v <= -FLT_MAX) return -INFINITY;
  if (v >= FLT_MAX) return INFINITY;
  return v;
}

}  // namespace

Recorder::Recorder(std::unique_ptr<RecordSource> source, Options& opts, lfd_dataset* ds,
                   const std::string& api)
    : source_(std::move(source)), ds_(ds), api_(api) {
  const EnvShape& s = source_->shape();
  horizon_ = static_cast<uint32_t>(
      opts.get_int("horizon", s.horizon, 0, 100000000, "episode step limit (0 = none)"));
  if (ds == nullptr) raise(LFD_E_INVALID_HANDLE, "argument 'ds' is NULL; expected a dataset");
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  check(lfd_dataset_info(ds, &info), "ds");
  if (info.action_kind != LFD_SPACE_BOX || info.obs_dim != s.obs_dim || info.act_dim != s.act_dim)
    raise(LFD_E_DIMENSION,
          "the dataset has obs_dim %u and act_dim %u (%s); the mapping gives obs_dim %u and "
          "act_dim %u (box)",
          info.obs_dim, info.act_dim, info.action_kind == LFD_SPACE_BOX ? "box" : "discrete",
          s.obs_dim, s.act_dim);
  // The mapping's bounds become the dataset's when it has none (so policies
  // trained on it keep inside them); other bounds are refused, as
  // lfd_record refuses them.
  std::vector<float> low(s.act_dim), high(s.act_dim);
  check(lfd_dataset_action_bounds(ds, low.data(), high.data()), "lfd_dataset_action_bounds");
  bool none = true;
  for (size_t i = 0; i < low.size(); ++i) none = none && std::isinf(low[i]) && std::isinf(high[i]);
  std::vector<float> want_low(s.act_dim, -INFINITY), want_high(s.act_dim, INFINITY);
  for (size_t i = 0; i < s.low.size(); ++i) {
    want_low[i] = as_bound(s.low[i]);
    want_high[i] = as_bound(s.high[i]);
  }
  if (!none) {
    for (size_t i = 0; i < low.size(); ++i)
      if (low[i] != want_low[i] || high[i] != want_high[i])
        raise(LFD_E_DIMENSION,
              "the dataset's action bounds [%g, %g] for action %zu differ from the mapping's "
              "[%g, %g]",
              static_cast<double>(low[i]), static_cast<double>(high[i]), i,
              static_cast<double>(want_low[i]), static_cast<double>(want_high[i]));
  }
  // Everything is checked: now the dataset learns what it lacks.
  if (info.num_fields == 0)
    for (const Field& f : s.fields)
      check(lfd_dataset_set_field(ds, f.name.c_str(), f.offset, f.size), "lfd_dataset_set_field");
  if (none && !s.low.empty())
    check(lfd_dataset_set_action_bounds(ds, want_low.data(), want_high.data()),
          "lfd_dataset_set_action_bounds");
  obs_.assign(s.obs_dim, 0.0f);
  next_.assign(s.obs_dim, 0.0f);
}

Recorder::~Recorder() {
  if (open_) lfd_dataset_discard_episode(ds_);
}

void Recorder::begin(int32_t quality_level) {
  if (open_) raise(LFD_E_STATE, "an episode is already open; call %s_end first", api_.c_str());
  source_->check_start();
  source_->observe(next_.data());
  for (size_t i = 0; i < next_.size(); ++i)
    if (!std::isfinite(next_[i]))
      raise(LFD_E_NUMERIC, "observation value %zu of the host's state is %g; cannot begin there", i,
            static_cast<double>(next_[i]));
  check(lfd_dataset_begin_episode(ds_, quality_level), "lfd_dataset_begin_episode");
  obs_ = next_;
  source_->begin();
  source_->mark();
  steps_ = 0;
  open_ = true;
}

void Recorder::step(const float* act, float* reward_out, uint32_t* flags_out) {
  if (!open_) raise(LFD_E_STATE, "no open episode; call %s_begin first", api_.c_str());
  if (act == nullptr) raise(LFD_E_INVALID_ARGUMENT, "argument 'act' is NULL");
  const uint32_t act_dim = source_->shape().act_dim;
  for (uint32_t i = 0; i < act_dim; ++i)
    if (!std::isfinite(act[i]))
      raise(LFD_E_NUMERIC, "act[%u] is %g; every action value must be finite", i,
            static_cast<double>(act[i]));
  if (source_->failed()) {
    // Not a normal transition: close the episode without it.
    const uint32_t flags = LFD_END_TRUNCATED | LFD_END_SIM_FAILURE;
    if (steps_ > 0) {
      check(lfd_dataset_end_episode(ds_, obs_.data(), flags), "lfd_dataset_end_episode");
    } else {
      lfd_dataset_discard_episode(ds_);
    }
    open_ = false;
    if (reward_out != nullptr) *reward_out = 0.0f;
    if (flags_out != nullptr) *flags_out = flags;
    return;
  }
  source_->observe(next_.data());
  for (size_t i = 0; i < next_.size(); ++i)
    if (!std::isfinite(next_[i]))
      raise(LFD_E_NUMERIC, "observation value %zu is %g after the host's step", i,
            static_cast<double>(next_[i]));
  float reward = 0.0f;
  uint32_t flags = 0;
  source_->evaluate(act, &reward, &flags);
  check(lfd_dataset_add_step(ds_, obs_.data(), act, reward), "lfd_dataset_add_step");
  ++steps_;
  obs_.swap(next_);
  if (horizon_ > 0 && steps_ >= horizon_ && (flags & LFD_END_TERMINATED) == 0)
    flags |= LFD_END_TRUNCATED;
  if (flags != 0) {
    check(lfd_dataset_end_episode(ds_, obs_.data(), flags), "lfd_dataset_end_episode");
    open_ = false;
  } else {
    source_->mark();
  }
  if (reward_out != nullptr) *reward_out = reward;
  if (flags_out != nullptr) *flags_out = flags;
}

void Recorder::end(uint32_t end_flags) {
  if (!open_) raise(LFD_E_STATE, "no open episode to end; call %s_begin first", api_.c_str());
  check(lfd_dataset_end_episode(ds_, obs_.data(), end_flags), "lfd_dataset_end_episode");
  open_ = false;
}

void Recorder::set_goal(const char* name, const double* values, uint32_t n) {
  source_->set_goal(name, values, n);
}

namespace {

std::mutex g_mutex;
// Live recorders by handle, with their busy flag. A handle is not the
// recorder's address but a number never issued twice (as liblfd's registry
// does with its generations; an adapter may use only liblfd's public calls,
// so it cannot share that registry): a destroyed recorder's handle can never
// name a later recorder that happens to reuse the address. Handles are
// looked up, never dereferenced.
// "LFD", the family, then a counter: never a heap address.
uint64_t g_next_handle = 1;
using Table = std::map<const void*, std::pair<std::unique_ptr<Recorder>, bool>>;
Table& table() {
  static auto* t = new Table;
  return *t;
}

}  // namespace

void* add_recorder(std::unique_ptr<Recorder> r, char family) {
  std::lock_guard<std::mutex> lock(g_mutex);
  const uint64_t value = 0x4c46440000000000ull |
                         (static_cast<uint64_t>(static_cast<unsigned char>(family)) << 32) |
                         (g_next_handle++ & 0xffffffffull);
  void* h = reinterpret_cast<void*>(static_cast<uintptr_t>(value));
  table()[h] = {std::move(r), false};
  return h;
}

void destroy_recorder(const void* h) {
  if (h == nullptr) return;
  std::unique_ptr<Recorder> r;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    auto it = table().find(h);
    if (it == table().end())
      raise(LFD_E_INVALID_HANDLE, "recorder %p is destroyed or not a recorder", h);
    if (it->second.second) raise(LFD_E_BUSY, "recorder %p is in use by another thread", h);
    r = std::move(it->second.first);
    table().erase(it);
  }
  // Destroyed outside the lock (it may call liblfd).
}

RecorderUse::RecorderUse(const void* h) : h_(h), r_(nullptr) {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto it = table().find(h);
  if (it == table().end())
    raise(LFD_E_INVALID_HANDLE, "recorder %p is NULL, destroyed or not a recorder", h);
  if (it->second.second) raise(LFD_E_BUSY, "recorder %p is in use by another thread", h);
  it->second.second = true;
  r_ = it->second.first.get();
}

RecorderUse::~RecorderUse() {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto it = table().find(h_);
  if (it != table().end()) it->second.second = false;
}

}  // namespace lfd_adapter
