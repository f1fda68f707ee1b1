// The learning-curve recorder (see curve.h).
#include "learners/curve.h"

#include <sys/stat.h>

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>

#include "core/error.h"
#include "eval/evaluate.h"
#include "policy/policy.h"

namespace lfd {

namespace {

const char* const kFixedColumns[] = {"steps",       "wall_seconds", "train_return", "train_success",
                                     "eval_return", "eval_std",     "eval_success", "eval_length"};

// %.9g round-trips a float and is plenty for a double on a curve; NaN is an
// empty cell so that spreadsheets and `lfd plot` see "no value".
void append_cell(std::string& line, double v) {
  line += ',';
  if (std::isnan(v)) return;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  line += buf;
}

[[noreturn]] void fail_io(const std::string& path, int err) {
  fail(LFD_E_IO, "cannot write the learning curve '%s': %s", path.c_str(), std::strerror(err));
}

// The data rows (without the header) of an existing curve file whose steps
// cell is <= max_steps, each with its newline. A missing file has none.
std::string kept_rows(const std::string& path, uint64_t max_steps) {
  std::string kept;
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return kept;
  std::string text;
  char buf[8192];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  size_t pos = text.find('\n');  // skip the header
  if (pos == std::string::npos) return kept;
  ++pos;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();  // a torn last line is dropped below
    const std::string line = text.substr(pos, end - pos);
    const bool complete = end < text.size();
    pos = end + 1;
    if (!complete || line.empty()) continue;
    char* stop = nullptr;
    errno = 0;
    const unsigned long long steps = std::strtoull(line.c_str(), &stop, 10);
    if (stop == line.c_str() || *stop != ',' || errno != 0) continue;
    if (steps <= max_steps) kept += line + '\n';
  }
  return kept;
}

}  // namespace

CurveOptions read_curve_options(ConfigReader& r, bool only_if_given) {
  CurveOptions o;
  if (only_if_given && !r.has("curve_file") && !r.has("eval_every") && !r.has("eval_episodes") &&
      !r.has("eval_seed"))
    return o;
  o.file = r.get_string("curve_file", "");
  o.eval_every = static_cast<uint64_t>(r.get_int("eval_every", 10000, 0, int64_t{1} << 50));
  o.eval_episodes = static_cast<uint32_t>(r.get_int("eval_episodes", 10, 1, 1000000));
  o.eval_seed = static_cast<uint64_t>(r.get_int("eval_seed", 1000000, 0, INT64_MAX));
  return o;
}

CurveRecorder::CurveRecorder(const CurveOptions& o, std::vector<std::string> value_columns)
    : opt_(o), next_eval_(o.eval_every) {
  for (const char* c : kFixedColumns) columns_.emplace_back(c);
  for (std::string& c : value_columns) columns_.push_back(std::move(c));
}

void CurveRecorder::resume_clock() {
  if (clock_running_) return;
  clock_start_ = std::chrono::steady_clock::now();
  clock_running_ = true;
}

void CurveRecorder::pause_clock() {
  if (!clock_running_) return;
  wall_before_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start_).count();
  clock_running_ = false;
}

double CurveRecorder::wall_seconds() const {
  double w = wall_before_;
  if (clock_running_) {
    w += std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start_).count();
  }
  return w;
}

bool CurveRecorder::evaluate_now(const Env& env, const std::function<PolicySnapshot()>& policy,
                                 EvalResult* out) {
  const std::string& name = env.spec().name;
  if (name != eval_env_name_ || (!eval_env_ && !eval_env_failed_)) {
    eval_env_name_ = name;
    eval_env_.reset();
    eval_env_failed_ = false;
    try {
      eval_env_ = make_env(name, Config());
    } catch (const Error&) {
      // A host env's name is not a spec (or names a task this process cannot
      // make): its curve has no evaluation columns.
      eval_env_failed_ = true;
    }
  }
  if (!eval_env_) return false;
  const Policy p(policy());
  check_compatible(p, *eval_env_);
  *out = evaluate(p, *eval_env_, opt_.eval_episodes, opt_.eval_seed);
  return true;
}

void CurveRecorder::record(const Env* env, const CurveRow& row,
                           const std::function<PolicySnapshot()>& policy) {
  if (!enabled()) return;
  const size_t n_values = columns_.size() - std::size(kFixedColumns);
  if (row.values.size() != n_values) {
    fail(LFD_E_INVALID_ARGUMENT, "curve row has %zu values; expected %zu (one per column)",
         row.values.size(), n_values);
  }
  const double wall = wall_seconds();

  double eval_return = NAN, eval_std = NAN, eval_success = NAN, eval_length = NAN;
  const bool due = opt_.eval_every > 0 && row.steps >= next_eval_;
  if (due) {
    // Evaluation time is not learner time: keep it out of wall_seconds.
    const bool was_running = clock_running_;
    pause_clock();
    EvalResult r;
    bool ok = false;
    try {
      ok = env != nullptr && evaluate_now(*env, policy, &r);
    } catch (...) {
      if (was_running) resume_clock();
      throw;
    }
    if (was_running) resume_clock();
    if (ok) {
      eval_return = r.mean_return;
      eval_std = r.std_return;
      eval_success = r.success_rate;
      eval_length = r.mean_length;
    }
  }

  std::string line = std::to_string(row.steps);
  append_cell(line, wall);
  append_cell(line, row.train_return);
  append_cell(line, row.train_success);
  append_cell(line, eval_return);
  append_cell(line, eval_std);
  append_cell(line, eval_success);
  append_cell(line, eval_length);
  for (double v : row.values) append_cell(line, v);
  line += '\n';

  std::string text;
  const char* mode = "ab";
  if (truncate_pending_ || !header_written_) {
    mode = "wb";
    for (size_t i = 0; i < columns_.size(); ++i) {
      if (i) text += ',';
      text += columns_[i];
    }
    text += '\n';
    if (truncate_pending_) text += kept_rows(opt_.file, truncate_after_);
  }
  text += line;

  // Regular files only (a FIFO without a reader would block the learner).
  struct stat st {};
  if (::stat(opt_.file.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    fail(LFD_E_IO, "cannot write learning curve '%s': not a regular file", opt_.file.c_str());
  FILE* f = std::fopen(opt_.file.c_str(), mode);
  if (!f) fail_io(opt_.file, errno);
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int write_err = errno;
  if (std::fclose(f) != 0) fail_io(opt_.file, errno);
  if (!wrote) fail_io(opt_.file, write_err ? write_err : EIO);

  // Only a written row moves the state on, so a failed call can be retried.
  header_written_ = true;
  truncate_pending_ = false;
  last_steps_ = row.steps;
  if (due) next_eval_ = (row.steps / opt_.eval_every + 1) * opt_.eval_every;
}

void CurveRecorder::describe(StateArchive& ar) {
  ar.pack("curve_counters", next_eval_, last_steps_);
  std::vector<double> wall;
  if (ar.saving()) wall = {wall_seconds()};
  ar.item("curve_wall_seconds", wall, 1);
  if (ar.saving()) return;
  if (!std::isfinite(wall[0]) || wall[0] < 0)
    ar.reject("'curve_wall_seconds' must hold one finite time >= 0");
  wall_before_ = wall[0];
  clock_running_ = false;
  truncate_pending_ = true;
  truncate_after_ = last_steps_;
  header_written_ = false;
}

}  // namespace lfd
