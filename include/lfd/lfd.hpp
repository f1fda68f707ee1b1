/*
 * lfd.hpp -- a header-only C++17 face over the C API of lfd.h.
 *
 * Nothing here adds behaviour: every member calls one lfd_* function. What it
 * adds is C++ ownership and errors:
 *  - handles are move-only RAII objects (Config, Dataset, Env, VecEnv,
 *    Learner, Policy) that destroy themselves; get() gives the C handle for
 *    calls this file does not wrap, release() gives up ownership;
 *  - a failed call throws lfd::cpp::Error carrying the status and the
 *    lfd_last_error() message (copied at once: the C string lives only until
 *    the next call on the thread);
 *  - strings, byte images and lists come back as std::string,
 *    std::vector<uint8_t> and std::vector, read with the 1.2 buffer and list
 *    protocols (see lfd.h, "Conventions");
 *  - progress callbacks are std::function; an exception thrown inside one
 *    stops the call (it returns LFD_E_CANCELLED to lfd) and is rethrown to
 *    the caller once lfd has returned, so no C++ exception crosses lfd's C
 *    frames.
 *
 * Like lfd.h it is the same for every host: link liblfd (or, for Policy
 * alone, liblfd_runtime). Include it instead of, or after, lfd.h.
 */
#ifndef LFD_LFD_HPP_
#define LFD_LFD_HPP_

#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lfd/lfd.h"

namespace lfd::cpp {

/** A failed lfd call: its status and lfd_last_error()'s message. */
class Error : public std::runtime_error {
 public:
  Error(lfd_status status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  lfd_status status() const noexcept { return status_; }
  /** "LFD_E_FORMAT" and so on. */
  const char* status_name() const noexcept { return lfd_status_name(status_); }

 private:
  lfd_status status_;
};

/** Throws Error when status is not LFD_OK; `context`, if given, is put in
 *  front of the message ("loading demos.lfdd: lfd_dataset_load: ..."). */
inline void check(lfd_status status, const char* context = nullptr) {
  if (status == LFD_OK) return;
  std::string message = lfd_last_error();
  if (message.empty()) message = lfd_status_name(status);
  if (context != nullptr && *context != '\0') message = std::string(context) + ": " + message;
  throw Error(status, message);
}

/** A string out of a call with the 1.2 buffer protocol,
 *  read(buf, capacity, length_out): the length first, then the value.
 *  nullopt when the call answers LFD_E_NOT_FOUND (a key that is not set). */
template <typename Read>
std::optional<std::string> read_string(Read&& read) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    size_t length = 0;
    lfd_status s = read(nullptr, 0, &length);
    if (s == LFD_E_NOT_FOUND) return std::nullopt;
    check(s);
    std::string value(length + 1, '\0');
    s = read(&value[0], value.size(), &length);
    if (s == LFD_OK) {
      value.resize(length);
      return value;
    }
    if (s != LFD_E_BUFFER_TOO_SMALL) check(s);  // else it grew in between: ask again
  }
  throw Error(LFD_E_INTERNAL, "a value kept changing size while being read");
}

/** Every string of a list with the 1.2 list protocol,
 *  read(index, buf, capacity, length_out), up to LFD_LIST_END. */
template <typename Read>
std::vector<std::string> read_list(Read&& read) {
  std::vector<std::string> out;
  for (uint32_t i = 0;; ++i) {
    size_t length = 0;
    const lfd_status s = read(i, nullptr, 0, &length);
    if (s == LFD_LIST_END) return out;
    check(s);
    out.push_back(*read_string([&](char* b, size_t c, size_t* n) { return read(i, b, c, n); }));
  }
}

/** Progress of a long call; return false to stop it (LFD_E_CANCELLED). */
using ProgressFn = std::function<bool(const lfd_progress&)>;

namespace detail {

// Carries a ProgressFn through lfd's C callback and keeps what it threw.
struct ProgressBridge {
  const ProgressFn* fn;
  std::exception_ptr thrown;

  explicit ProgressBridge(const ProgressFn& f) : fn(f ? &f : nullptr) {}
  lfd_progress_fn c_fn() const { return fn ? &ProgressBridge::call : nullptr; }
  void* user() { return this; }
  static int32_t call(const lfd_progress* p, void* user) noexcept {
    auto* self = static_cast<ProgressBridge*>(user);
    try {
      return (*self->fn)(*p) ? 0 : 1;
    } catch (...) {
      self->thrown = std::current_exception();
      return 1;
    }
  }
  // After the call: the callback's exception first, then the status.
  void finish(lfd_status status, const char* context = nullptr) {
    if (thrown) std::rethrow_exception(thrown);
    check(status, context);
  }
};

}  // namespace detail

/** A move-only owner of one lfd handle. */
template <typename T, lfd_status (*Destroy)(T*)>
class Handle {
 public:
  Handle() noexcept = default;
  explicit Handle(T* handle) noexcept : h_(handle) {}
  Handle(Handle&& other) noexcept : h_(other.release()) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) reset(other.release());
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  T* get() const noexcept { return h_; }
  explicit operator bool() const noexcept { return h_ != nullptr; }
  /** Gives up ownership: the caller destroys the returned handle. */
  T* release() noexcept {
    T* h = h_;
    h_ = nullptr;
    return h;
  }
  /** Destroys the held handle (if any) and holds `handle`. */
  void reset(T* handle = nullptr) noexcept {
    if (h_ != nullptr) Destroy(h_);
    h_ = handle;
  }

 private:
  T* h_ = nullptr;
};

/** Key/value settings (lfd_config_*). */
class Config : public Handle<lfd_config, lfd_config_destroy> {
 public:
  using Handle::Handle;
  static Config create() {
    lfd_config* c = nullptr;
    check(lfd_config_create(&c));
    return Config(c);
  }
  /** A config holding `pairs`. */
  static Config create(const std::vector<std::pair<std::string, std::string>>& pairs) {
    Config c = create();
    for (const auto& kv : pairs) c.set(kv.first, kv.second);
    return c;
  }
  Config& set(const std::string& key, const std::string& value) {
    check(lfd_config_set(get(), key.c_str(), value.c_str()));
    return *this;
  }
  /** "k=v;k2=v2", all or nothing. */
  Config& parse(const std::string& text) {
    check(lfd_config_parse(get(), text.c_str()));
    return *this;
  }
  std::optional<std::string> value(const std::string& key) const {
    return read_string([&](char* b, size_t c, size_t* n) {
      return lfd_config_value(get(), key.c_str(), b, c, n);
    });
  }
  std::vector<std::string> keys() const {
    return read_list([&](uint32_t i, char* b, size_t c, size_t* n) {
      return lfd_config_key_at(get(), i, b, c, n);
    });
  }
};

/** A named observation field. */
struct Field {
  std::string name;
  uint32_t offset = 0, size = 0;
};

namespace detail {
template <typename H, typename At>
std::vector<Field> read_fields(H h, At at) {
  std::vector<Field> out;
  for (uint32_t i = 0;; ++i) {
    Field f;
    size_t length = 0;
    const lfd_status s = at(h, i, nullptr, 0, &length, &f.offset, &f.size);
    if (s == LFD_LIST_END) return out;
    check(s);
    f.name = *read_string([&](char* b, size_t c, size_t* n) {
      return at(h, i, b, c, n, nullptr, nullptr);
    });
    out.push_back(std::move(f));
  }
}
}  // namespace detail

/** An environment (lfd_env_*). */
class Env : public Handle<lfd_env, lfd_env_destroy> {
 public:
  using Handle::Handle;
  /** "builtin:point_reach", "mujoco:hopper?reward=sparse", ... */
  static Env create(const std::string& spec, const Config* cfg = nullptr) {
    lfd_env* e = nullptr;
    check(lfd_env_create(spec.c_str(), cfg ? cfg->get() : nullptr, &e));
    return Env(e);
  }
  struct lfd_env_info info() const {
    struct lfd_env_info i = LFD_ENV_INFO_INIT;
    check(lfd_env_info(get(), &i));
    return i;
  }
  /** Writes obs_dim floats. */
  void reset(uint64_t seed, float* obs_out) { check(lfd_env_reset(get(), seed, obs_out)); }
  /** Returns the end flags (LFD_END_*). */
  uint32_t step(const float* act, float* obs_out, float* reward_out) {
    uint32_t flags = 0;
    check(lfd_env_step(get(), act, obs_out, reward_out, &flags));
    return flags;
  }
  std::vector<Field> fields() const { return detail::read_fields(get(), lfd_env_field_at); }
};

/** Every task spec lfd can create (lfd_env_spec_at). */
inline std::vector<std::string> env_specs() {
  return read_list(
      [](uint32_t i, char* b, size_t c, size_t* n) { return lfd_env_spec_at(i, b, c, n); });
}

/** A task's options in one line (lfd_env_description). */
inline std::string describe_env(const std::string& spec) {
  return *read_string(
      [&](char* b, size_t c, size_t* n) { return lfd_env_description(spec.c_str(), b, c, n); });
}

/** A pool of envs stepped together (lfd_vec_env_*). */
class VecEnv : public Handle<lfd_vec_env, lfd_vec_env_destroy> {
 public:
  using Handle::Handle;
  static VecEnv create(const std::string& spec, const Config* cfg, uint32_t num_envs,
                       uint32_t num_threads) {
    lfd_vec_env* v = nullptr;
    check(lfd_vec_env_create(spec.c_str(), cfg ? cfg->get() : nullptr, num_envs, num_threads,
                             &v));
    return VecEnv(v);
  }
};

/** Demonstrations (lfd_dataset_*). */
class Dataset : public Handle<lfd_dataset, lfd_dataset_destroy> {
 public:
  using Handle::Handle;
  static Dataset create(uint32_t obs_dim, uint32_t act_dim) {
    lfd_dataset* d = nullptr;
    check(lfd_dataset_create(obs_dim, act_dim, &d));
    return Dataset(d);
  }
  static Dataset create_discrete(uint32_t obs_dim, uint32_t n_actions) {
    lfd_dataset* d = nullptr;
    check(lfd_dataset_create_discrete(obs_dim, n_actions, &d));
    return Dataset(d);
  }
  /** An empty dataset with the spaces, fields and bounds of `env`. */
  static Dataset for_env(const Env& env) {
    lfd_dataset* d = nullptr;
    check(lfd_dataset_create_for_env(env.get(), &d));
    return Dataset(d);
  }
  static Dataset load(const std::string& path) {
    lfd_dataset* d = nullptr;
    check(lfd_dataset_load(path.c_str(), &d));
    return Dataset(d);
  }
  static Dataset load_memory(const void* bytes, size_t size) {
    lfd_dataset* d = nullptr;
    check(lfd_dataset_load_memory(bytes, size, &d));
    return Dataset(d);
  }
  void save(const std::string& path) const { check(lfd_dataset_save(get(), path.c_str())); }
  void append(const Dataset& other) { check(lfd_dataset_append(get(), other.get())); }
  struct lfd_dataset_info info() const {
    struct lfd_dataset_info i = LFD_DATASET_INFO_INIT;
    check(lfd_dataset_info(get(), &i));
    return i;
  }
  std::vector<lfd_level_info> levels() const {
    std::vector<lfd_level_info> out;
    for (uint32_t i = 0;; ++i) {
      lfd_level_info l = LFD_LEVEL_INFO_INIT;
      const lfd_status s = lfd_dataset_level_at(get(), i, &l);
      if (s == LFD_LIST_END) return out;
      check(s);
      out.push_back(l);
    }
  }
  lfd_episode_info episode(uint64_t index) const {
    lfd_episode_info e = LFD_EPISODE_INFO_INIT;
    check(lfd_dataset_episode_at(get(), index, &e));
    return e;
  }
  void set_metadata(const std::string& key, const std::string& value) {
    check(lfd_dataset_set_metadata(get(), key.c_str(), value.c_str()));
  }
  std::optional<std::string> metadata(const std::string& key) const {
    return read_string([&](char* b, size_t c, size_t* n) {
      return lfd_dataset_metadata(get(), key.c_str(), b, c, n);
    });
  }
  std::vector<std::string> metadata_keys() const {
    return read_list([&](uint32_t i, char* b, size_t c, size_t* n) {
      return lfd_dataset_metadata_key_at(get(), i, b, c, n);
    });
  }
  std::vector<Field> fields() const { return detail::read_fields(get(), lfd_dataset_field_at); }
  void set_field(const std::string& name, uint32_t offset, uint32_t size) {
    check(lfd_dataset_set_field(get(), name.c_str(), offset, size));
  }
  void begin_episode(int32_t quality_level) {
    check(lfd_dataset_begin_episode(get(), quality_level));
  }
  void add_step(const float* obs, const float* act, float reward) {
    check(lfd_dataset_add_step(get(), obs, act, reward));
  }
  void end_episode(const float* final_obs, uint32_t end_flags) {
    check(lfd_dataset_end_episode(get(), final_obs, end_flags));
  }
};

/** A trained, self-contained policy (lfd_policy_*). */
class Policy : public Handle<lfd_policy, lfd_policy_destroy> {
 public:
  using Handle::Handle;
  static Policy load(const std::string& path) {
    lfd_policy* p = nullptr;
    check(lfd_policy_load(path.c_str(), &p));
    return Policy(p);
  }
  static Policy load_memory(const void* bytes, size_t size) {
    lfd_policy* p = nullptr;
    check(lfd_policy_load_memory(bytes, size, &p));
    return Policy(p);
  }
  void save(const std::string& path) const { check(lfd_policy_save(get(), path.c_str())); }
  /** The whole .lfdp image. */
  std::vector<uint8_t> serialize() const {
    size_t size = 0;
    check(lfd_policy_serialize(get(), nullptr, 0, &size));
    std::vector<uint8_t> bytes(size);
    check(lfd_policy_serialize(get(), bytes.data(), bytes.size(), &size));
    bytes.resize(size);
    return bytes;
  }
  void act(const float* obs, float* act_out) const {
    check(lfd_policy_act(get(), obs, act_out));
  }
  void act_batch(uint32_t n, const float* obs, float* act_out) const {
    check(lfd_policy_act_batch(get(), n, obs, act_out));
  }
  struct lfd_policy_info info() const {
    struct lfd_policy_info i = LFD_POLICY_INFO_INIT;
    check(lfd_policy_info(get(), &i));
    return i;
  }
  std::optional<std::string> metadata(const std::string& key) const {
    return read_string([&](char* b, size_t c, size_t* n) {
      return lfd_policy_metadata(get(), key.c_str(), b, c, n);
    });
  }
  std::vector<std::string> metadata_keys() const {
    return read_list([&](uint32_t i, char* b, size_t c, size_t* n) {
      return lfd_policy_metadata_key_at(get(), i, b, c, n);
    });
  }
};

/** A training algorithm and its state (lfd_learner_*). */
class Learner : public Handle<lfd_learner, lfd_learner_destroy> {
 public:
  using Handle::Handle;
  static Learner create(const std::string& algorithm, const Config* cfg = nullptr) {
    lfd_learner* l = nullptr;
    check(lfd_learner_create(algorithm.c_str(), cfg ? cfg->get() : nullptr, &l));
    return Learner(l);
  }
  static Learner load_checkpoint(const std::string& path) {
    lfd_learner* l = nullptr;
    check(lfd_learner_load_checkpoint(path.c_str(), &l));
    return Learner(l);
  }
  void add_demonstrations(const Dataset& ds) {
    check(lfd_learner_add_demonstrations(get(), ds.get()));
  }
  /** The env an online learner interacts with (not owned; keep it alive). */
  void set_env(Env& env) { check(lfd_learner_set_env(get(), env.get())); }
  /** Trains for `budget` units (0: the learner's default). */
  void train(uint64_t budget = 0, const ProgressFn& progress = ProgressFn()) {
    detail::ProgressBridge bridge(progress);
    bridge.finish(lfd_learner_train(get(), budget, bridge.c_fn(), bridge.user()));
  }
  lfd_train_report iterate() {
    lfd_train_report r = LFD_TRAIN_REPORT_INIT;
    check(lfd_learner_iterate(get(), &r));
    return r;
  }
  Policy export_policy() const {
    lfd_policy* p = nullptr;
    check(lfd_learner_export_policy(get(), &p));
    return Policy(p);
  }
  void save_checkpoint(const std::string& path) const {
    check(lfd_learner_save_checkpoint(get(), path.c_str()));
  }
};

/** Every registered algorithm (lfd_learner_algorithm_at). */
inline std::vector<std::string> algorithms() {
  return read_list([](uint32_t i, char* b, size_t c, size_t* n) {
    return lfd_learner_algorithm_at(i, b, c, n);
  });
}

/** lfd_eval: `episodes` deterministic episodes, episode i reset with seed + i. */
inline lfd_eval_result evaluate(const Policy& policy, Env& env, uint32_t episodes,
                                uint64_t seed = 0, const ProgressFn& progress = ProgressFn()) {
  detail::ProgressBridge bridge(progress);
  lfd_eval_options o = LFD_EVAL_OPTIONS_INIT;
  o.episodes = episodes;
  o.seed = seed;
  o.progress = bridge.c_fn();
  o.user = bridge.user();
  lfd_eval_result r = LFD_EVAL_RESULT_INIT;
  bridge.finish(lfd_eval(policy.get(), env.get(), &o, &r));
  return r;
}

/** lfd_record: rolls out `policy` (nullptr: the env's scripted expert) and
 *  appends the episodes to `ds`. */
inline void record(Env& env, const Policy* policy, const lfd_record_options& options,
                   Dataset& ds, const ProgressFn& progress = ProgressFn()) {
  detail::ProgressBridge bridge(progress);
  bridge.finish(lfd_record(env.get(), policy ? policy->get() : nullptr, &options, ds.get(),
                           bridge.c_fn(), bridge.user()));
}

}  // namespace lfd::cpp

#endif /* LFD_LFD_HPP_ */
