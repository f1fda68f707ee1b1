// Learning curves of the online learners: one CSV row per iteration with the
// env steps, the learner's wall time, the training return and success, an
// evaluation of the current deterministic policy every `eval_every` env
// steps, and the learner's own losses / KL columns. `lfd plot` draws these
// files (docs/curves.md has the column list and the plot command).
//
// Config keys (read by every online learner through read_curve_options):
//   curve_file     path of the CSV, "" = no curve (default)
//   eval_every     env steps between evaluations (0 = only the training
//                  return; default 10000)
//   eval_episodes  episodes per evaluation (default 10)
//   eval_seed      first reset seed of each evaluation (default 1000000;
//                  every evaluation uses the same seeds)
//
// Evaluation runs on a separate env made with make_env(name of the training
// env); a host (callback) env cannot be copied, so its curve has empty
// evaluation cells, as has an offline learner's given no env. Evaluation never touches the learner's RNG or envs, so a
// curve changes nothing in training (and checkpoint resume stays bit-exact).
//
// Resume: describe() keeps the next evaluation step and the wall time so
// far. The first row written after loading rewrites the file keeping only the
// rows with steps <= the steps at load time (the rows an interrupted run
// wrote after its checkpoint are dropped), so a resumed run's file is the
// uninterrupted run's file up to wall time.
#ifndef LFD_SDK_LEARNERS_CURVE_H_
#define LFD_SDK_LEARNERS_CURVE_H_

#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "data/state_archive.h"
#include "data/policy_snapshot.h"
#include "env/env.h"

namespace lfd {

struct EvalResult;  // eval/evaluate.h

struct CurveOptions {
  std::string file;
  uint64_t eval_every = 10000;
  uint32_t eval_episodes = 10;
  uint64_t eval_seed = 1000000;
};

// Reads the four keys above from r (so they are known to r.finish()).
// only_if_given: none of them is read (nor resolved into the learner's
// config) unless one is set, so a learner that gained a curve after lfd 1.1
// (bc, vins) still saves a 1.1 checkpoint's config exactly as it was.
CurveOptions read_curve_options(ConfigReader& r, bool only_if_given = false);

// One iteration's numbers. NaN = empty cell.
struct CurveRow {
  uint64_t steps = 0;            // env steps done after the iteration
  double train_return = NAN;     // mean raw return of episodes ended in it
  double train_success = NAN;    // their success fraction
  std::vector<double> values;    // the learner's columns, in the constructor's order
};

class CurveRecorder {
 public:
  CurveRecorder() = default;
  // value_columns: the learner's own column names (e.g. "policy_loss",
  // "value_loss", "entropy", "approx_kl", "kl_ref"), after the fixed ones:
  //   steps,wall_seconds,train_return,train_success,eval_return,eval_std,
  //   eval_success,eval_length
  CurveRecorder(const CurveOptions& o, std::vector<std::string> value_columns);

  bool enabled() const { return !opt_.file.empty(); }
  const CurveOptions& options() const { return opt_; }

  // Starts (or continues) the wall clock; call at the start of each training
  // call's work so time spent outside the learner is not counted.
  void resume_clock();
  void pause_clock();

  // After each iteration: evaluates `policy()` when row.steps has reached
  // the next evaluation step (then schedules the one after), appends the
  // row and flushes. `env` is the training env (its spec name is copied),
  // or nullptr for none (an offline learner's: no evaluation).
  // Throws LFD_E_IO naming the file when it cannot be written (the caller's
  // iteration has already happened; the recorder stays consistent so a
  // later call can retry). Does nothing when not enabled().
  void record(const Env* env, const CurveRow& row,
              const std::function<PolicySnapshot()>& policy);

  // The next evaluation step, the last row's steps and the wall time so far
  // as state entries ("curve_counters", "curve_wall_seconds"). Loading
  // (LFD_E_FORMAT for bad entries) makes the next row rewrite the file.
  void describe(StateArchive& ar);

 private:
  // Implementation-defined (owned by curve.cc).
  double wall_seconds() const;
  // False when the training env cannot be re-made (host env).
  bool evaluate_now(const Env& env, const std::function<PolicySnapshot()>& policy,
                    EvalResult* out);
  CurveOptions opt_;
  std::vector<std::string> columns_;
  uint64_t next_eval_ = 0;
  double wall_before_ = 0;           // seconds accumulated before the clock's start
  bool clock_running_ = false;
  std::chrono::steady_clock::time_point clock_start_;
  bool header_written_ = false;
  bool truncate_pending_ = false;    // set by loading
  uint64_t truncate_after_ = 0;      // keep rows with steps <= this
  uint64_t last_steps_ = 0;          // steps of the last row written
  std::string eval_env_name_;
  std::shared_ptr<Env> eval_env_;    // made lazily from the training env's name
  bool eval_env_failed_ = false;
};

// The recorder's clock running for a scope: resumed on construction, paused
// when the scope ends, by return or by exception.
class CurveClock {
 public:
  explicit CurveClock(CurveRecorder& c) : c_(c) { c_.resume_clock(); }
  ~CurveClock() { c_.pause_clock(); }
  CurveClock(const CurveClock&) = delete;
  CurveClock& operator=(const CurveClock&) = delete;

 private:
  CurveRecorder& c_;
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_CURVE_H_
