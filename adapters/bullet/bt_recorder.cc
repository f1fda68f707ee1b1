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
      : map_(world, m),
        limits_(read_body_limits(opts)),
        shape_(map_.env_shape("bullet recorder", map_.horizon())) {}

  const lfd_adapter::EnvShape& shape() const override { return shape_; }

  void check_start() const override {
    if (!map_.bodies().healthy(limits_.max_position, limits_.max_velocity))
      lfd_adapter::raise(LFD_E_NUMERIC,
                         "a body of the host's world is not finite or beyond the bounds "
                         "(max_position %g m, max_velocity %g m/s); cannot begin there",
                         limits_.max_position, limits_.max_velocity);
  }

  void begin() override { map_.begin_episode(); }
  void mark() override {}
  bool failed() const override { return !map_.bodies().healthy(limits_.max_position, limits_.max_velocity); }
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
  BodyLimits limits_;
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
