#include "bt_recorder.h"

#include "adapter_error.h"
#include "bt_mapping.h"
#include "bt_world_mapping.h"
#include "world_bodies.h"

namespace lfd_bullet {

namespace {

class BtRecordSource : public lfd_adapter::RecordSource {
 public:
  BtRecordSource(btDiscreteDynamicsWorld* world, const Mapping& m, lfd_adapter::Options& opts)
      : map_(world, m) {
    max_position_ = opts.get_double("max_position", kDefaultMaxPosition, 1e-3, 1e5,
                                    "a body farther from the origin (m) is a sim failure");
    max_velocity_ = opts.get_double("max_velocity", kDefaultMaxVelocity, 1e-3, 1e5,
                                    "a faster body (m/s, rad/s) is a sim failure");
    shape_.name = "bullet recorder";
    shape_.obs_dim = map_.obs_dim();
    shape_.act_dim = map_.act_dim();
    shape_.fields = map_.fields();
    shape_.low.assign(shape_.act_dim, -1.0f);
    shape_.high.assign(shape_.act_dim, 1.0f);
    shape_.horizon = map_.horizon();
  }

  const lfd_adapter::EnvShape& shape() const override { return shape_; }

  void check_start() const override {
    if (!map_.bodies().healthy(max_position_, max_velocity_))
      lfd_adapter::raise(LFD_E_NUMERIC,
                         "a body of the host's world is not finite or beyond the bounds "
                         "(max_position %g m, max_velocity %g m/s); cannot begin there",
                         max_position_, max_velocity_);
  }

  void begin() override { map_.begin_episode(); }
  void mark() override {}
  bool failed() const override { return !map_.bodies().healthy(max_position_, max_velocity_); }
  void observe(float* obs) override { map_.observe(obs); }

  void evaluate(const float* act, float* reward, uint32_t* end_flags) override {
    *end_flags = map_.end_flags();
    *reward = static_cast<float>(map_.reward(act));
  }

  void set_goal(const char* name, const double* values, uint32_t n) override {
    map_.goals().set(name, values, n);
  }

 private:
  WorldMapping map_;
  double max_position_ = kDefaultMaxPosition;
  double max_velocity_ = kDefaultMaxVelocity;
  lfd_adapter::EnvShape shape_;
};

}  // namespace

std::unique_ptr<lfd_adapter::Recorder> make_recorder(btDiscreteDynamicsWorld* world,
                                                     const std::string& mapping,
                                                     lfd_adapter::Options& opts, lfd_dataset* ds) {
  const Mapping m = parse_mapping(mapping);
  return std::make_unique<lfd_adapter::Recorder>(std::make_unique<BtRecordSource>(world, m, opts),
                                                 opts, ds, "lfd_bullet_recorder");
}

}  // namespace lfd_bullet
