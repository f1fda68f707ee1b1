#include "handles.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

namespace lfd::cli {

void write_file(const std::string& path, const std::string& bytes) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw Failure(LFD_E_IO, "cannot write '" + path + "': " + std::strerror(errno));
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) {
    throw Failure(LFD_E_IO, "cannot write '" + path + "': " + std::strerror(ok ? errno : err));
  }
}

Env make_env(const std::string& spec) {
  lfd_env* env = nullptr;
  check(lfd_env_create(spec.c_str(), nullptr, &env));
  return Env(env);
}

struct lfd_env_info env_info(lfd_env* env) {
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  check(lfd_env_info(env, &info));
  return info;
}

struct lfd_dataset_info dataset_info(const lfd_dataset* ds) {
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  check(lfd_dataset_info(ds, &info));
  return info;
}

struct lfd_policy_info policy_info(const lfd_policy* policy) {
  struct lfd_policy_info info = LFD_POLICY_INFO_INIT;
  check(lfd_policy_info(policy, &info));
  return info;
}

Dataset make_dataset_for(lfd_env* env) {
  lfd_dataset* ds = nullptr;
  check(lfd_dataset_create_for_env(env, &ds));
  return Dataset(ds);
}

Dataset load_dataset(const std::string& path) {
  lfd_dataset* ds = nullptr;
  check(lfd_dataset_load(path.c_str(), &ds));
  return Dataset(ds);
}

Policy load_policy(const std::string& path) {
  lfd_policy* policy = nullptr;
  check(lfd_policy_load(path.c_str(), &policy));
  return Policy(policy);
}

std::optional<std::string> dataset_metadata(const lfd_dataset* ds, const std::string& key) {
  return lfd::cpp::read_string([&](char* buf, size_t cap, size_t* len) {
    return lfd_dataset_metadata(ds, key.c_str(), buf, cap, len);
  });
}

std::optional<std::string> policy_metadata(const lfd_policy* policy, const std::string& key) {
  return lfd::cpp::read_string([&](char* buf, size_t cap, size_t* len) {
    return lfd_policy_metadata(policy, key.c_str(), buf, cap, len);
  });
}

lfd_eval_result evaluate(const lfd_policy* policy, lfd_env* env, uint32_t episodes,
                         uint64_t seed, lfd_progress_fn cb, void* user) {
  lfd_eval_options o = LFD_EVAL_OPTIONS_INIT;
  o.episodes = episodes;
  o.seed = seed;
  o.progress = cb;
  o.user = user;
  lfd_eval_result r = LFD_EVAL_RESULT_INIT;
  check(lfd_eval(policy, env, &o, &r));
  return r;
}

Config make_config(const std::vector<std::string>& items) {
  if (items.empty()) return Config();
  lfd_config* raw = nullptr;
  check(lfd_config_create(&raw));
  Config cfg(raw);
  for (const std::string& item : items) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError("--config expects key=value, got '" + item + "'");
    }
    check(lfd_config_set(cfg.get(), item.substr(0, eq).c_str(), item.substr(eq + 1).c_str()));
  }
  return cfg;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  size_t i = 0;
  while (i < text.size()) {
    size_t j = text.find(sep, i);
    if (j == std::string::npos) j = text.size();
    if (j > i) parts.push_back(text.substr(i, j - i));
    i = j + 1;
  }
  return parts;
}

std::vector<std::string> task_specs() { return lfd::cpp::env_specs(); }

}  // namespace lfd::cli
