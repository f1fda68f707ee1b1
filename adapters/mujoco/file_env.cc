#include "file_env.h"

#include "adapter_error.h"
#include "mj_guard.h"

namespace lfd_mujoco {

namespace {

// The Mapping member is built before the constructor body runs; if the
// mapping is refused, the MjEnv base (already built) frees an owned model.
// The model pointer is checked first so Mapping sees a valid one.
const mjModel* checked(const mjModel* m) {
  if (m == nullptr) lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "MuJoCo model is NULL");
  return m;
}

}  // namespace

MappedEnv::MappedEnv(mjModel* m, mjData* d, bool owns, const char* mapping,
                     lfd_adapter::Options& opts, const std::string& default_name)
    : MjEnv(m, d, owns, 1), mapping_(mapping, checked(m)) {
  const int fs_default = mapping_.frame_skip() > 0 ? mapping_.frame_skip() : 1;
  frame_skip_ = static_cast<int>(opts.get_int("frame_skip", fs_default, 1, 1000,
                                              "MuJoCo steps per env step"));
  shape_.horizon = static_cast<uint32_t>(opts.get_int(
      "horizon", mapping_.horizon(), 0, 100000000, "episode step limit (0 = none)"));
  reset_noise_ = opts.get_double("reset_noise", 0.0, 0.0, 10.0,
                                 "uniform noise added to qpos and qvel at reset");
  shape_.name = opts.get_string("name", default_name, "the env's name");
  shape_.obs_dim = mapping_.obs_dim();
  shape_.act_dim = mapping_.act_dim();
  shape_.low = mapping_.low();
  shape_.high = mapping_.high();
  shape_.fields = mapping_.fields();
  shape_.has_expert = false;
  init_shape();
}

void MappedEnv::on_reset(lfd_adapter::Rng& rng) {
  if (reset_noise_ > 0.0) {
    for (int i = 0; i < m_->nq; ++i) d_->qpos[i] += rng.uniform(-reset_noise_, reset_noise_);
    for (int i = 0; i < m_->nv; ++i) d_->qvel[i] += rng.uniform(-reset_noise_, reset_noise_);
  }
  mapping_.sample_goals(rng);
  mapping_.begin_episode();
}

void MappedEnv::set_goal(const char* name, const double* values, uint32_t n, float* obs) {
  mapping_.goals().set(name, values, n);
  if (obs != nullptr) observe(obs);
}

void MappedEnv::apply_action(const float* act) { mapping_.apply(act, d_); }

void MappedEnv::before_physics() { mapping_.snapshot(d_); }

void MappedEnv::evaluate(const float* act, float* reward, uint32_t* end_flags) {
  *reward = mapping_.reward(d_, act);
  *end_flags = mapping_.end_flags(d_);
}

void MappedEnv::observe(float* obs) { mapping_.observe(d_, obs); }

std::string file_env_name(const std::string& path) {
  std::string base = path.substr(path.find_last_of('/') == std::string::npos
                                     ? 0
                                     : path.find_last_of('/') + 1);
  if (base.size() > 4 && base.compare(base.size() - 4, 4, ".xml") == 0)
    base.erase(base.size() - 4);
  return "mujoco:file:" + base;
}

std::unique_ptr<MappedEnv> make_file_env(const std::string& path, const char* mapping,
                                         lfd_adapter::Options& opts) {
  if (mapping == nullptr) lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "argument 'mapping' is NULL");
  mjModel* m = load_model_file(path);
  // MappedEnv frees m if it throws (MjEnv takes it first).
  return std::make_unique<MappedEnv>(m, nullptr, true, mapping, opts, file_env_name(path));
}

}  // namespace lfd_mujoco
