#include "recorder.h"

#include <cmath>
#include <string>

#include "adapter_error.h"
#include "mj_env.h"

namespace lfd_mujoco {

using lfd_adapter::raise;

namespace {

constexpr int kWatched[4] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC, mjWARN_BADCTRL};

bool finite_within(const mjtNum* x, int n) {
  for (int i = 0; i < n; ++i)
    if (!(std::fabs(x[i]) <= kBlowUp)) return false;
  return true;
}

class MjRecordSource : public lfd_adapter::RecordSource {
 public:
  MjRecordSource(const mjModel* m, mjData* d, const char* mapping)
      : m_(m), d_(d), mapping_(mapping, m) {
    shape_.name = "mujoco recorder";
    shape_.obs_dim = mapping_.obs_dim();
    shape_.act_dim = mapping_.act_dim();
    shape_.low = mapping_.low();
    shape_.high = mapping_.high();
    shape_.fields = mapping_.fields();
    shape_.horizon = mapping_.horizon();
  }

  const lfd_adapter::EnvShape& shape() const override { return shape_; }

  void check_start() const override {
    if (!finite_within(d_->qpos, m_->nq) || !finite_within(d_->qvel, m_->nv))
      raise(LFD_E_NUMERIC, "the host's state is not finite (or beyond %g); cannot begin there",
            kBlowUp);
  }

  void begin() override { mapping_.begin_episode(); }

  void mark() override {
    mapping_.snapshot(d_);
    for (int i = 0; i < 4; ++i) warnings_[i] = d_->warning[kWatched[i]].number;
    time_ = d_->time;
  }

  bool failed() const override {
    for (int i = 0; i < 4; ++i)
      if (d_->warning[kWatched[i]].number != warnings_[i]) return true;
    return d_->time < time_ || !finite_within(d_->qpos, m_->nq) ||
           !finite_within(d_->qvel, m_->nv) || !finite_within(d_->act, m_->na);
  }

  void observe(float* obs) override { mapping_.observe(d_, obs); }

  void evaluate(const float* act, float* reward, uint32_t* end_flags) override {
    *reward = mapping_.reward(d_, act);
    *end_flags = mapping_.end_flags(d_);
  }

  void set_goal(const char* name, const double* values, uint32_t n) override {
    mapping_.goals().set(name, values, n);
  }

 private:
  const mjModel* m_;
  mjData* d_;
  Mapping mapping_;
  lfd_adapter::EnvShape shape_;
  int warnings_[4] = {0, 0, 0, 0};
  double time_ = 0.0;
};

}  // namespace

std::unique_ptr<lfd_adapter::Recorder> make_recorder(const mjModel* m, mjData* d,
                                                     const char* mapping,
                                                     lfd_adapter::Options& opts, lfd_dataset* ds) {
  if (m == nullptr) raise(LFD_E_INVALID_ARGUMENT, "argument 'model' is NULL");
  if (d == nullptr) raise(LFD_E_INVALID_ARGUMENT, "argument 'data' is NULL");
  if (mapping == nullptr) raise(LFD_E_INVALID_ARGUMENT, "argument 'mapping' is NULL");
  return std::make_unique<lfd_adapter::Recorder>(std::make_unique<MjRecordSource>(m, d, mapping),
                                                 opts, ds, "lfd_mujoco_recorder");
}

}  // namespace lfd_mujoco
