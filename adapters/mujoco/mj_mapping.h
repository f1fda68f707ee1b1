// The declarative mapping text of lfd_mujoco_env_create_from_file, _attach
// and the recorder: which parts of a model form the named observation
// fields, which actuators take the action, and how reward, termination and
// success are computed. The grammar is documented in docs/envs/mujoco.md.
//
// A Mapping is parsed and resolved against one model (every name checked:
// an unknown one is LFD_E_FORMAT naming the line, the name, the closest
// names and the valid ones); after that its runtime calls (observe, apply,
// snapshot, reward, end_flags) read mjData directly, allocate nothing and
// make no MuJoCo call that can raise mju_error.
#ifndef LFD_ADAPTERS_MUJOCO_MJ_MAPPING_H_
#define LFD_ADAPTERS_MUJOCO_MJ_MAPPING_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adapter_env.h"
#include "adapter_goals.h"
#include "adapter_rng.h"

namespace lfd_mujoco {

// A thing with a world position: body:NAME, site:NAME, geom:NAME in the
// model, or a mapping's goal:NAME / const:NAME (adapter_goals.h).
struct ObjRef {
  static constexpr int kGoal = -2;  // type of a goal or constant; id indexes the Goals
  int type = mjOBJ_BODY;            // mjOBJ_BODY, mjOBJ_SITE, mjOBJ_GEOM or kGoal
  int id = -1;
};

// A vector read from mjData.
struct Quantity {
  enum Kind {
    kQpos,      // qpos of joints (idx: qpos addresses)
    kQvel,      // qvel of joints (idx: dof addresses)
    kSensor,    // sensordata (idx: addresses)
    kCtrl,      // ctrl of the mapped actuators (idx: actuator ids)
    kPos,       // world position of a (axes)
    kQuat,      // world orientation of a (w x y z)
    kLinVel,    // world linear velocity of a (axes)
    kAngVel,    // world angular velocity of a (axes)
    kRelPos,    // position of b minus position of a (axes)
    kDistance,  // |pos b - pos a| over the axes
    kTime,      // d->time
  };
  Kind kind = kTime;
  ObjRef a, b;
  std::vector<int> idx;
  lfd_adapter::Axes axes;
  bool whole_goal = false;  // kPos of a goal without axes: all its values
  const lfd_adapter::Goals* goals = nullptr;  // for goal references
  uint32_t size = 1;
  std::string text;  // as written, for messages

  // Writes `size` values.
  void eval(const mjModel* m, const mjData* d, double* out) const;
  // A scalar quantity's value.
  double scalar(const mjModel* m, const mjData* d) const;
};

// A test on a scalar: below v, above v, outside lo hi, inside lo hi.
struct Condition {
  enum Kind { kBelow, kAbove, kOutside, kInside };
  Kind kind = kBelow;
  double lo = 0.0;
  double hi = 0.0;
  bool holds(double v) const;
};

struct Check {
  Quantity q;  // scalar
  Condition cond;
  int line = 0;
};

struct RewardTerm {
  enum Kind { kAlive, kCtrlSq, kVelocity, kWhen, kValue };
  Kind kind = kAlive;
  double weight = 0.0;
  Quantity q;  // kVelocity: the position coordinate; kWhen/kValue: the scalar
  Condition cond;
  int slot = -1;  // kVelocity: index into the snapshot
};

class Mapping {
 public:
  // Parses `text` and resolves it against m. Throws AdapterError:
  // LFD_E_FORMAT ("mapping line N: ...") or LFD_E_INVALID_ARGUMENT (NULL).
  Mapping(const char* text, const mjModel* m);
  Mapping(Mapping&&) = default;

  uint32_t obs_dim() const { return obs_dim_; }
  uint32_t act_dim() const { return static_cast<uint32_t>(actuators_.size()); }
  const std::vector<lfd_adapter::Field>& fields() const { return fields_; }
  const std::vector<int>& actuators() const { return actuators_; }
  // act_dim bounds from the actuators' ctrlrange (FLT_MAX where an actuator
  // is not ctrllimited), or empty when none is limited.
  const std::vector<float>& low() const { return low_; }
  const std::vector<float>& high() const { return high_; }
  // From the text; 0 = not given.
  uint32_t horizon() const { return horizon_; }
  int frame_skip() const { return frame_skip_; }
  bool has_success() const { return !success_.empty(); }
  // The mapping's constants and goals (`const`, `goal` lines).
  lfd_adapter::Goals& goals() { return *goals_; }
  const lfd_adapter::Goals& goals() const { return *goals_; }
  uint32_t success_hold() const { return hold_.steps(); }

  // ---- runtime: no allocation ----
  void observe(const mjData* d, float* obs) const;
  // ctrl[actuator k] = act[k].
  void apply(const float* act, mjData* d) const;
  // Remembers the time and the positions the velocity terms need (call
  // before the physics of a step, or at the start of an episode).
  void snapshot(const mjData* d);
  // The reward of the transition since the last snapshot, for action act.
  float reward(const mjData* d, const float* act) const;
  // LFD_END_TERMINATED (a terminate check holds) | LFD_END_SUCCESS (a
  // success check has held on success_hold steps running; success also ends
  // the episode, as TERMINATED). Counts the step for success_hold.
  uint32_t end_flags(const mjData* d);
  // A new episode: the success streak restarts.
  void begin_episode() { hold_.reset(); }
  // Draws the `goal NAME uniform` goals (env reset).
  void sample_goals(lfd_adapter::Rng& rng) { goals_->sample(rng); }
  // The mapping's share of an env state: the success streak (when
  // success_hold > 1), then the goals' values.
  uint32_t state_dim() const { return hold_.state_dim() + goals_->state_dim(); }
  void get_state(double* out) const;
  void set_state(const double* in);
  // Throws what set_state would throw, changing nothing.
  void check_state(const double* in) const;

 private:
  struct ObsPart {
    Quantity q;
    uint32_t offset = 0;
    size_t field = 0;  // index into fields_
  };

  void parse_line(const std::vector<std::string>& tok, int line);

  const mjModel* m_;
  // On the heap: quantities keep a pointer to it, which a move keeps valid.
  std::unique_ptr<lfd_adapter::Goals> goals_ = std::make_unique<lfd_adapter::Goals>();
  lfd_adapter::SuccessHold hold_;
  std::vector<ObsPart> obs_;
  std::vector<lfd_adapter::Field> fields_;
  uint32_t obs_dim_ = 0;
  std::vector<int> actuators_;
  std::vector<float> low_, high_;
  std::vector<RewardTerm> reward_;
  std::vector<Check> terminate_;
  std::vector<Check> success_;
  uint32_t horizon_ = 0;
  int frame_skip_ = 0;
  int horizon_line_ = 0, frame_skip_line_ = 0;  // where each was given (0: not yet)
  double snap_time_ = 0.0;
  std::vector<double> snap_;         // one value per velocity term
  mutable std::vector<double> tmp_;  // eval scratch, sized at parse time
};

// The closest names to `name` among `valid` (edit distance), for messages.
std::vector<std::string> closest_names(const std::string& name,
                                       const std::vector<std::string>& valid, size_t max);

}  // namespace lfd_mujoco

#endif  // LFD_ADAPTERS_MUJOCO_MJ_MAPPING_H_
