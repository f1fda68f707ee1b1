// The parts of a mapping text that both adapters' grammars share (the
// "goal terms" of docs/envs/bullet.md and docs/envs/mujoco.md):
//
//   const NAME V...                     a constant vector (1..16 values)
//   goal NAME V...                      a goal: these values until the host
//                                       sets others (*_set_goal)
//   goal NAME uniform LO HI [LO HI...]  a goal drawn at every env reset,
//                                       uniform per value, from the seed
//   success_hold N                      success counts once its condition
//                                       has held on N consecutive steps
//
// and the references to them (`goal:NAME`, `const:NAME`, usable wherever a
// mapping takes a point) and the axis selections (`x`, `xy`, `xz`, ...)
// that positions and distances take.
#ifndef LFD_ADAPTERS_COMMON_ADAPTER_GOALS_H_
#define LFD_ADAPTERS_COMMON_ADAPTER_GOALS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "adapter_rng.h"

namespace lfd_adapter {

// Most values a constant or goal may have.
constexpr uint32_t kMaxGoalValues = 16;

// An axis selection: the world axes 0..2 picked, in order.
struct Axes {
  int axis[3] = {0, 1, 2};
  int n = 3;
};

// True when s is an axis selection ("x", "yz", "xzy", no repeats).
bool is_axes(const std::string& s);
// The selection of an is_axes() string.
Axes parse_axes(const std::string& s);
// "xyz", "xy", ... for messages and canonical names.
std::string axes_text(const Axes& a);

// The named vectors of one mapping (constants and goals, one namespace).
class Goals {
 public:
  // Parses a `const` or `goal` line (tokens[0] is the keyword). `where`
  // prefixes every message ("mapping line 3"). Throws AdapterError
  // LFD_E_FORMAT: a bad count or number, a name given twice, lo above hi.
  void parse(const std::vector<std::string>& tokens, const std::string& where);
  // Resolves a reference token: "goal:NAME" or "const:NAME" -> the index
  // of that vector, -1 when tok is not such a reference. A reference to an
  // unknown name, or to a constant written as goal: (or the reverse), is
  // LFD_E_FORMAT naming the declared ones.
  int find_ref(const std::string& tok, const std::string& where) const;
  static bool is_ref(const std::string& tok);

  size_t count() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  const std::string& name(size_t i) const { return items_[i].name; }
  uint32_t size(size_t i) const { return static_cast<uint32_t>(items_[i].value.size()); }
  const double* value(size_t i) const { return items_[i].value.data(); }
  // The value as a point over `axes`: out[k] for axis axes.axis[k]. A
  // vector of 3 values is x y z (picked by the axes); a vector of as many
  // values as axes is taken in order. check_point() refuses any other size
  // at parse time.
  void point(size_t i, const Axes& axes, double* out) const;
  void check_point(size_t i, const Axes& axes, const std::string& where) const;

  // Draws every `uniform` goal from rng, in declaration order.
  void sample(Rng& rng);
  // Sets goal `name` to n values: LFD_E_INVALID_ARGUMENT (NULL name or
  // values), LFD_E_NOT_FOUND (no goal of that name, listing the goals),
  // LFD_E_UNSUPPORTED (a constant), LFD_E_DIMENSION (n differs from the
  // goal's size), LFD_E_NUMERIC (NaN/Inf). Nothing changes on error.
  void set(const char* name, const double* values, uint32_t n);

  // The goals' values (constants excluded) as state: their count, and
  // get/set in declaration order.
  uint32_t state_dim() const;
  void get_state(double* out) const;
  // LFD_E_NUMERIC for a non-finite value (nothing changes).
  void set_state(const double* in);

 private:
  struct Item {
    std::string name;
    bool constant = false;
    bool uniform = false;
    std::vector<double> value, lo, hi;
  };
  std::string names() const;
  std::vector<Item> items_;
};

// `success_hold N`: the success condition must hold on N consecutive steps.
class SuccessHold {
 public:
  // Parses a `success_hold` line; LFD_E_FORMAT for a bad or repeated one.
  void parse(const std::vector<std::string>& tokens, const std::string& where);
  uint32_t steps() const { return steps_; }
  // Whether the streak is part of the state: only when N > 1 (with N = 1
  // the first success ends the episode, so there is no streak to keep).
  uint32_t state_dim() const { return steps_ > 1 ? 1u : 0u; }
  void reset() { streak_ = 0; }
  // Counts one step; true when the condition has now held N steps running.
  bool update(bool holds) {
    streak_ = holds ? streak_ + 1 : 0;
    return streak_ >= steps_;
  }
  uint32_t streak() const { return streak_; }
  void get_state(double* out) const;
  // LFD_E_INVALID_ARGUMENT for a streak that is not an integer in 0..N.
  void set_state(const double* in);

 private:
  uint32_t steps_ = 1;
  uint32_t streak_ = 0;
  bool seen_ = false;
};

}  // namespace lfd_adapter

#endif  // LFD_ADAPTERS_COMMON_ADAPTER_GOALS_H_
