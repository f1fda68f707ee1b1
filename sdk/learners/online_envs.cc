#include "learners/online_envs.h"

#include "core/error.h"

namespace lfd {

VecEnv& OnlineEnvs::bind(Env* env, uint32_t num_envs, uint32_t num_threads, const EnvShape& shape,
                         const char* owner) {
  // Copies are made from the env's name: a differently named env (other
  // options) needs new copies.
  if (vec_ && name_ == env->spec().name) {
    view_->set_target(env);
    return *vec_;
  }
  vec_.reset();
  view_ = nullptr;
  std::vector<std::unique_ptr<Env>> envs;
  auto view = std::make_unique<rl::EnvView>(env);
  rl::EnvView* v = view.get();
  envs.push_back(std::move(view));
  const std::string name = env->spec().name;
  for (uint32_t i = 1; i < num_envs; ++i) {
    // A host env that can copy itself (lfd_env_callbacks.clone) is copied
    // so; any other is made again from its name.
    std::unique_ptr<Env> e = env->clone();
    if (e == nullptr) {
      try {
        e = make_env(name, Config());
      } catch (const Error& err) {
        fail(LFD_E_CONFIG, "%s: 'num_envs' = %u needs copies of the env, made from its name "
             "'%s', which failed (%s); a host (callback) env needs a clone callback for "
             "num_envs > 1", owner, num_envs, name.c_str(), err.what());
      }
    }
    if (!shape.fits(e->spec()))
      fail(LFD_E_CONFIG, "%s: env made from '%s' differs from the given env; a host (callback) "
           "env needs a clone callback for num_envs > 1", owner, name.c_str());
    envs.push_back(std::move(e));
  }
  vec_ = std::make_unique<VecEnv>(std::move(envs), num_threads);
  view_ = v;
  name_ = name;
  return *vec_;
}

void OnlineEnvs::set_target(Env* env) {
  if (view_) view_->set_target(env);
}

void OnlineEnvs::drop() {
  vec_.reset();
  view_ = nullptr;
  name_.clear();
}

}  // namespace lfd
