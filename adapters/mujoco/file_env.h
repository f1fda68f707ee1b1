// An env over any MuJoCo model and a mapping text (mapping.h): the model
// from an MJCF file (owned), or a host's model and data (attach.h,
// borrowed). Options (cfg): frame_skip, horizon, reset_noise, name.
#ifndef LFD_ADAPTERS_MUJOCO_FILE_ENV_H_
#define LFD_ADAPTERS_MUJOCO_FILE_ENV_H_

#include <memory>
#include <string>

#include "adapter_options.h"
#include "mj_mapping.h"
#include "mj_env.h"

namespace lfd_mujoco {

class MappedEnv : public MjEnv {
 public:
  // owns: free m (and d) at the end; a throw frees them too when owned.
  // d NULL: make (and own) the data. default_name: the env's name unless
  // the "name" option says otherwise.
  MappedEnv(mjModel* m, mjData* d, bool owns, const char* mapping, lfd_adapter::Options& opts,
            const std::string& default_name);

  const Mapping& mapping() const { return mapping_; }
  const mjData* data() const { return d_; }
  void set_goal(const char* name, const double* values, uint32_t n, float* obs) override;

 protected:
  // After the reset noise: the `uniform` goals are drawn, the success
  // streak restarts.
  void on_reset(lfd_adapter::Rng& rng) override;
  void apply_action(const float* act) override;
  void before_physics() override;
  void evaluate(const float* act, float* reward, uint32_t* end_flags) override;
  void observe(float* obs) override;
  // The mapping's success streak and goals (Mapping::state_dim).
  uint32_t extra_state_dim() const override { return mapping_.state_dim(); }
  void get_extra_state(double* out) const override { mapping_.get_state(out); }
  void set_extra_state(const double* in) override { mapping_.set_state(in); }
  void check_extra_state(const double* in) const override { mapping_.check_state(in); }

 private:
  Mapping mapping_;
  double reset_noise_ = 0.0;
};

// lfd_mujoco_env_create_from_file's env: LFD_E_IO, LFD_E_FORMAT (MJCF or
// mapping), LFD_E_CONFIG.
std::unique_ptr<MappedEnv> make_file_env(const std::string& path, const char* mapping,
                                         lfd_adapter::Options& opts);

// The default name of a file env: "mujoco:file:<file name without .xml>".
std::string file_env_name(const std::string& path);

}  // namespace lfd_mujoco

#endif  // LFD_ADAPTERS_MUJOCO_FILE_ENV_H_
