#include "recorder.h"

#include <cfloat>
#include <cmath>
#include <map>
#include <mutex>
#include <string>

#include "adapter_error.h"
#include "mj_env.h"

namespace lfd_mujoco {

using lfd_adapter::check;
using lfd_adapter::raise;

namespace {

constexpr int kWatched[4] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC, mjWARN_BADCTRL};

// Checked before the Mapping member is built from them.
const char* checked_args(const mjModel* m, const mjData* d, const char* mapping) {
  if (m == nullptr) raise(LFD_E_INVALID_ARGUMENT, "argument 'model' is NULL");
  if (d == nullptr) raise(LFD_E_INVALID_ARGUMENT, "argument 'data' is NULL");
  if (mapping == nullptr) raise(LFD_E_INVALID_ARGUMENT, "argument 'mapping' is NULL");
  return mapping;
}

bool finite_within(const mjtNum* x, int n) {
  for (int i = 0; i < n; ++i)
    if (!(std::fabs(x[i]) <= kBlowUp)) return false;
  return true;
}

}  // namespace

Recorder::Recorder(const mjModel* m, mjData* d, const char* mapping, lfd_adapter::Options& opts,
                   lfd_dataset* ds)
    : m_(m), d_(d), mapping_(checked_args(m, d, mapping), m),
      ds_(ds) {
  horizon_ = static_cast<uint32_t>(opts.get_int("horizon", mapping_.horizon(), 0, 100000000,
                                                "episode step limit (0 = none)"));
  if (ds == nullptr) raise(LFD_E_INVALID_HANDLE, "argument 'ds' is NULL");
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  check(lfd_dataset_info(ds, &info), "ds");
  if (info.action_kind != LFD_SPACE_BOX || info.obs_dim != mapping_.obs_dim() ||
      info.act_dim != mapping_.act_dim())
    raise(LFD_E_DIMENSION,
          "the dataset has obs_dim %u and act_dim %u (%s); the mapping gives obs_dim %u and "
          "act_dim %u (box)",
          info.obs_dim, info.act_dim, info.action_kind == LFD_SPACE_BOX ? "box" : "discrete",
          mapping_.obs_dim(), mapping_.act_dim());
  if (info.num_fields == 0)
    for (const lfd_adapter::Field& f : mapping_.fields())
      check(lfd_dataset_set_field(ds, f.name.c_str(), f.offset, f.size), "lfd_dataset_set_field");
  // The actuators' control ranges become the dataset's action bounds when it
  // has none (so policies trained on it keep inside them).
  std::vector<float> low(mapping_.act_dim()), high(mapping_.act_dim());
  check(lfd_dataset_action_bounds(ds, low.data(), high.data()), "lfd_dataset_action_bounds");
  bool none = true;
  for (size_t i = 0; i < low.size(); ++i) none = none && std::isinf(low[i]) && std::isinf(high[i]);
  if (none && !mapping_.low().empty()) {
    for (size_t i = 0; i < low.size(); ++i) {
      low[i] = mapping_.low()[i] <= -FLT_MAX ? -INFINITY : mapping_.low()[i];
      high[i] = mapping_.high()[i] >= FLT_MAX ? INFINITY : mapping_.high()[i];
    }
    check(lfd_dataset_set_action_bounds(ds, low.data(), high.data()),
          "lfd_dataset_set_action_bounds");
  }
  obs_.assign(mapping_.obs_dim(), 0.0f);
  next_.assign(mapping_.obs_dim(), 0.0f);
}

Recorder::~Recorder() {
  if (open_) lfd_dataset_discard_episode(ds_);
}

void Recorder::remember_physics() {
  for (int i = 0; i < 4; ++i) warnings_[i] = d_->warning[kWatched[i]].number;
  time_ = d_->time;
}

bool Recorder::physics_failed() const {
  for (int i = 0; i < 4; ++i)
    if (d_->warning[kWatched[i]].number != warnings_[i]) return true;
  return d_->time < time_ || !finite_within(d_->qpos, m_->nq) ||
         !finite_within(d_->qvel, m_->nv) || !finite_within(d_->act, m_->na);
}

void Recorder::begin(int32_t quality_level) {
  if (open_) raise(LFD_E_STATE, "an episode is already open; call lfd_mujoco_recorder_end first");
  if (!finite_within(d_->qpos, m_->nq) || !finite_within(d_->qvel, m_->nv))
    raise(LFD_E_NUMERIC, "the host's state is not finite (or beyond %g); cannot begin there",
          kBlowUp);
  mapping_.observe(d_, next_.data());
  for (float v : next_)
    if (!std::isfinite(v)) raise(LFD_E_NUMERIC, "the observation of the host's state is not finite");
  check(lfd_dataset_begin_episode(ds_, quality_level), "lfd_dataset_begin_episode");
  obs_ = next_;
  mapping_.snapshot(d_);
  remember_physics();
  steps_ = 0;
  open_ = true;
}

void Recorder::step(const float* act, float* reward_out, uint32_t* flags_out) {
  if (!open_) raise(LFD_E_STATE, "no open episode; call lfd_mujoco_recorder_begin first");
  if (act == nullptr) raise(LFD_E_INVALID_ARGUMENT, "argument 'act' is NULL");
  for (uint32_t i = 0; i < mapping_.act_dim(); ++i)
    if (!std::isfinite(act[i]))
      raise(LFD_E_NUMERIC, "act[%u] is %g; every action value must be finite", i,
            static_cast<double>(act[i]));
  if (physics_failed()) {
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
  const float reward = mapping_.reward(d_, act);
  uint32_t flags = mapping_.end_flags(d_);
  mapping_.observe(d_, next_.data());
  for (float v : next_)
    if (!std::isfinite(v)) raise(LFD_E_NUMERIC, "the mapped observation is not finite");
  check(lfd_dataset_add_step(ds_, obs_.data(), act, reward), "lfd_dataset_add_step");
  ++steps_;
  obs_.swap(next_);
  if (horizon_ > 0 && steps_ >= horizon_ && (flags & LFD_END_TERMINATED) == 0)
    flags |= LFD_END_TRUNCATED;
  if (flags != 0) {
    check(lfd_dataset_end_episode(ds_, obs_.data(), flags), "lfd_dataset_end_episode");
    open_ = false;
  } else {
    mapping_.snapshot(d_);
    remember_physics();
  }
  if (reward_out != nullptr) *reward_out = reward;
  if (flags_out != nullptr) *flags_out = flags;
}

void Recorder::end(uint32_t end_flags) {
  if (!open_) raise(LFD_E_STATE, "no open episode to end");
  check(lfd_dataset_end_episode(ds_, obs_.data(), end_flags), "lfd_dataset_end_episode");
  open_ = false;
}

namespace internal {
namespace {

std::mutex g_mutex;
// Live recorders by handle, with their busy flag. A handle is not the
// recorder's address but a number never issued twice (as liblfd's registry
// does with its generations; an adapter may use only liblfd's public calls,
// so it cannot share that registry): a destroyed recorder's handle can never
// name a later recorder that happens to reuse the address. Handles are
// looked up, never dereferenced.
uint64_t g_next_handle = 0x4c46444d52000001ull;  // "LFDMR" + 1: not a heap address
std::map<const void*, std::pair<std::unique_ptr<Recorder>, bool>>& table() {
  static auto* t = new std::map<const void*, std::pair<std::unique_ptr<Recorder>, bool>>;
  return *t;
}

}  // namespace

void* add(std::unique_ptr<Recorder> r) {
  std::lock_guard<std::mutex> lock(g_mutex);
  void* h = reinterpret_cast<void*>(static_cast<uintptr_t>(g_next_handle++));
  table()[h] = {std::move(r), false};
  return h;
}

Recorder* acquire(const void* h) {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto it = table().find(h);
  if (it == table().end())
    raise(LFD_E_INVALID_HANDLE, "recorder %p is NULL, destroyed or not a recorder", h);
  if (it->second.second) raise(LFD_E_BUSY, "recorder %p is in use by another thread", h);
  it->second.second = true;
  return it->second.first.get();
}

void release(const void* h) noexcept {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto it = table().find(h);
  if (it != table().end()) it->second.second = false;
}

std::unique_ptr<Recorder> remove(const void* h) {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto it = table().find(h);
  if (it == table().end())
    raise(LFD_E_INVALID_HANDLE, "recorder %p is destroyed or not a recorder", h);
  if (it->second.second) raise(LFD_E_BUSY, "recorder %p is in use by another thread", h);
  std::unique_ptr<Recorder> r = std::move(it->second.first);
  table().erase(it);
  return r;
}

}  // namespace internal

}  // namespace lfd_mujoco
