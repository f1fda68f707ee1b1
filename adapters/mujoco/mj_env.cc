#include "mj_env.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "adapter_error.h"
#include "embedded_models.h"
#include "mj_guard.h"
#include "mj_render.h"

namespace lfd_mujoco {

using lfd_adapter::raise;

namespace {

// The warnings that mean the physics went bad: MuJoCo resets the data on
// the first three (mj_checkPos/Vel/Acc) and zeroes the controls on BADCTRL.
constexpr int kFailureWarnings[] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC,
                                    mjWARN_BADCTRL};

struct VfsDeleter {
  void operator()(mjVFS* v) const {
    mj_deleteVFS(v);  // frees the file buffers; cannot raise mju_error
    delete v;
  }
};

bool finite_within(const mjtNum* x, int n) {
  for (int i = 0; i < n; ++i)
    if (!(std::fabs(x[i]) <= kBlowUp)) return false;  // NaN fails too
  return true;
}

}  // namespace

mjModel* load_embedded_model(const std::string& file) {
  if (find_embedded_model(file) == nullptr) embedded_model_text(file);  // throws NOT_FOUND
  // mjVFS holds 2000 file names of 1000 bytes: far too big for the stack.
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  // Every embedded file goes in, so one model may <include> another.
  for (size_t i = 0; i < kNumEmbeddedModels; ++i) {
    const EmbeddedModel& e = kEmbeddedModels[i];
    mjVFS* v = vfs.get();
    int rc = 0;
    int* rcp = &rc;
    guarded("mj_makeEmptyFileVFS", [=] {
      *rcp = mj_makeEmptyFileVFS(v, e.name, static_cast<int>(e.size));
    });
    if (rc != 0)
      raise(LFD_E_INTERNAL, "mj_makeEmptyFileVFS('%s') returned %d", e.name, rc);
    const int idx = mj_findFileVFS(v, e.name);
    if (idx < 0) raise(LFD_E_INTERNAL, "embedded model '%s' not found in the VFS", e.name);
    std::memcpy(v->filedata[idx], e.data, e.size);
  }
  try {
    return load_xml(file.c_str(), vfs.get());
  } catch (const lfd_adapter::AdapterError& err) {
    throw lfd_adapter::AdapterError(err.status(),
                                    "embedded model '" + file + "': " + err.what());
  }
}

mjModel* load_model_file(const std::string& path) {
  // Regular files only: opening a FIFO without a writer would wait forever.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    raise(LFD_E_IO, "cannot read MJCF file '%s': not a regular file", path.c_str());
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr)
    raise(LFD_E_IO, "cannot read MJCF file '%s': %s", path.c_str(), std::strerror(errno));
  std::fclose(f);
  return load_xml(path.c_str(), nullptr);
}

MjEnv::MjEnv(mjModel* m, mjData* d, bool owns, int frame_skip)
    : m_(m), d_(d), frame_skip_(frame_skip), owns_(owns) {
  if (m == nullptr) raise(LFD_E_INVALID_ARGUMENT, "MuJoCo model is NULL");
  try {
    if (frame_skip < 1)
      raise(LFD_E_CONFIG, "frame_skip = %d; expected an integer >= 1", frame_skip);
    if (d_ == nullptr) {
      d_ = make_data(m_);
      made_data_ = true;
    }
    warning_before_.assign(mjNWARNING, 0);
  } catch (...) {
    // The destructor does not run for a throwing constructor: free here
    // what this object took.
    if (made_data_) delete_data(d_);
    if (owns_) {
      if (!made_data_) delete_data(d_);
      delete_model(m_);
    }
    throw;
  }
}

MjEnv::~MjEnv() {
  renderer_.reset();  // its GL objects before the model they were made from
  if (made_data_ || owns_) delete_data(d_);
  if (owns_) delete_model(m_);
}

void MjEnv::init_shape() {
  const lfd_adapter::EnvShape& s = shape_;
  const char* name = s.name.empty() ? "mujoco env" : s.name.c_str();
  if (s.obs_dim == 0) raise(LFD_E_INTERNAL, "%s: obs_dim is 0", name);
  if (s.act_dim == 0) raise(LFD_E_INTERNAL, "%s: act_dim is 0", name);
  if (s.low.size() != s.high.size() || (!s.low.empty() && s.low.size() != s.act_dim))
    raise(LFD_E_INTERNAL, "%s: action bounds have %zu/%zu values for act_dim %u", name,
          s.low.size(), s.high.size(), s.act_dim);
  for (size_t i = 0; i < s.low.size(); ++i)
    if (!(s.low[i] <= s.high[i]))
      raise(LFD_E_INTERNAL, "%s: action bound %zu: low %g is not below high %g", name, i,
            static_cast<double>(s.low[i]), static_cast<double>(s.high[i]));
  for (const lfd_adapter::Field& f : s.fields)
    if (f.name.empty() || f.size == 0 || f.offset + f.size > s.obs_dim)
      raise(LFD_E_INTERNAL, "%s: field '%s' [%u, +%u) does not fit obs_dim %u", name,
            f.name.c_str(), f.offset, f.size, s.obs_dim);
  shape_.state_dim = static_cast<uint32_t>(1 + m_->nq + m_->nv + m_->na + 7 * m_->nmocap) +
                     extra_state_dim();
  shape_.has_render = true;
}

bool MjEnv::state_ok() const {
  return finite_within(d_->qpos, m_->nq) && finite_within(d_->qvel, m_->nv) &&
         finite_within(d_->act, m_->na);
}

void MjEnv::forward() { lfd_mujoco::forward(m_, d_); }

void MjEnv::apply_action(const float* act) {
  const int n = m_->nu < static_cast<int>(shape_.act_dim) ? m_->nu
                                                          : static_cast<int>(shape_.act_dim);
  for (int i = 0; i < n; ++i) d_->ctrl[i] = act[i];
}

void MjEnv::reset(uint64_t seed, float* obs) {
  reset_data(m_, d_);
  lfd_adapter::Rng rng(seed);
  on_reset(rng);
  forward();
  steps_ = 0;
  observe(obs);
}

void MjEnv::step(const float* act, float* obs, float* reward, uint32_t* end_flags) {
  apply_action(act);
  before_physics();
  for (int w : kFailureWarnings) warning_before_[w] = d_->warning[w].number;
  const double t0 = d_->time;

  // One guard (one setjmp) for the frame_skip steps. Stop early once MuJoCo
  // has reset the data: the rest would simulate from the reset state.
  const mjModel* m = m_;
  mjData* d = d_;
  const int n = frame_skip_;
  const int* before = warning_before_.data();
  const int pstack = d->pstack;
  try {
    guarded("mj_step", [=] {
      for (int i = 0; i < n; ++i) {
        mj_step(m, d);
        if (d->warning[mjWARN_BADQPOS].number != before[mjWARN_BADQPOS] ||
            d->warning[mjWARN_BADQVEL].number != before[mjWARN_BADQVEL] ||
            d->warning[mjWARN_BADQACC].number != before[mjWARN_BADQACC])
          break;
      }
    });
  } catch (...) {
    d_->pstack = pstack;
    if (owns_ || made_data_) {
      try {
        reset_data(m_, d_);
      } catch (...) {
      }
    }
    throw;
  }
  ++steps_;

  bool failed = d_->time < t0 || !state_ok();
  for (int w : kFailureWarnings)
    if (d_->warning[w].number != warning_before_[w]) failed = true;
  if (failed) {
    // Not a normal transition: report it as an end, and give the (finite)
    // observation of the reset state.
    reset_data(m_, d_);
    forward();
    observe(obs);
    for (uint32_t i = 0; i < shape_.obs_dim; ++i)
      if (!std::isfinite(obs[i])) obs[i] = 0.0f;
    *reward = 0.0f;
    *end_flags = LFD_END_TRUNCATED | LFD_END_SIM_FAILURE;
    return;
  }
  *reward = 0.0f;
  *end_flags = 0;
  evaluate(act, reward, end_flags);
  observe(obs);
}

void MjEnv::get_state(double* state) {
  double* p = state;
  *p++ = d_->time;
  for (int i = 0; i < m_->nq; ++i) *p++ = d_->qpos[i];
  for (int i = 0; i < m_->nv; ++i) *p++ = d_->qvel[i];
  for (int i = 0; i < m_->na; ++i) *p++ = d_->act[i];
  for (int i = 0; i < 3 * m_->nmocap; ++i) *p++ = d_->mocap_pos[i];
  for (int i = 0; i < 4 * m_->nmocap; ++i) *p++ = d_->mocap_quat[i];
  get_extra_state(p);
}

void MjEnv::render(uint32_t width, uint32_t height, const char* camera, uint8_t* rgb) {
  if (renderer_ == nullptr) renderer_ = std::make_unique<Renderer>(m_);
  renderer_->render(m_, d_, width, height, camera, rgb);
}

void MjEnv::set_state(const double* state, float* obs) {
  for (uint32_t i = 0; i < shape_.state_dim; ++i)
    if (!std::isfinite(state[i]))
      raise(LFD_E_NUMERIC, "%s: state[%u] is %g; every value must be finite",
            shape_.name.c_str(), i, state[i]);
  check_extra_state(state + (shape_.state_dim - extra_state_dim()));
  const double* p = state;
  d_->time = *p++;
  for (int i = 0; i < m_->nq; ++i) d_->qpos[i] = *p++;
  for (int i = 0; i < m_->nv; ++i) d_->qvel[i] = *p++;
  for (int i = 0; i < m_->na; ++i) d_->act[i] = *p++;
  for (int i = 0; i < 3 * m_->nmocap; ++i) d_->mocap_pos[i] = *p++;
  for (int i = 0; i < 4 * m_->nmocap; ++i) d_->mocap_quat[i] = *p++;
  set_extra_state(p);
  forward();
  observe(obs);
}

}  // namespace lfd_mujoco
