// The interop library's own picture of a dataset: what every format reads
// into and writes from, and its two bridges to an lfd_dataset (through
// lfd.h's calls only, as adapters use liblfd).
#ifndef LFD_INTEROP_DATA_H_
#define LFD_INTEROP_DATA_H_

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "lfd/lfd_interop.h"

namespace lfd_interop {

// What every failure throws; the entry turns it into (status, message).
struct Failure : std::runtime_error {
  Failure(lfd_status s, const std::string& m) : std::runtime_error(m), status(s) {}
  lfd_status status;
};
[[noreturn]] void fail(lfd_status status, const char* fmt, ...)
    __attribute__((format(printf, 2, 3)));

struct Episode {
  int32_t level = 0;
  std::vector<float> obs;  // (steps + 1) rows of obs_dim
  std::vector<float> act;  // steps rows of act_dim
  std::vector<float> rew;  // steps
  uint32_t end_flags = 0;  // LFD_END_*
  size_t steps() const { return rew.size(); }
};

struct Field {
  std::string name;
  uint32_t offset = 0, size = 0;
};

struct Data {
  uint32_t obs_dim = 0, act_dim = 0;
  uint32_t n_actions = 0;  // > 0: discrete actions (one index per step)
  std::vector<Episode> episodes;
  std::vector<float> act_low, act_high, obs_low, obs_high;  // empty = unknown
  std::vector<Field> fields;
  std::string env_spec;
  std::map<std::string, std::string> metadata;
  bool levels_given = false;  // the file ranked its episodes itself
};

// An lfd_dataset made of `d` (every episode through lfd_dataset_add_episode,
// so liblfd's own checks apply; a refusal names `where`).
lfd_dataset* to_lfd(const Data& d, const std::string& where);
// Everything an lfd_dataset holds, read through lfd.h.
Data from_lfd(const lfd_dataset* ds);

// The "lfd" record: a JSON text that carries what a format has no key for
// (levels, end flags, fields, bounds, env spec, metadata, discrete n), so an
// export imports back bit for bit.
std::string lfd_record(const Data& d);
// Applies a record to `d` (whose episodes are read): levels and end flags
// per episode, and the rest. LFD_E_FORMAT naming `where` when malformed or
// when its episode count differs.
void apply_lfd_record(const std::string& json, Data& d, const std::string& where);

// The bytes of a whole file; LFD_E_IO naming it when it cannot be read.
std::string read_whole_file(const std::string& path);

// Float text that strtof reads back to the same float ("inf", "-inf" too).
std::string float_text(float v);

// Atomic output: a temporary name beside `path`; commit() renames it over
// `path` (after fsync); otherwise the destructor removes it.
class AtomicOutput {
 public:
  explicit AtomicOutput(const std::string& path, bool directory = false);
  ~AtomicOutput();
  const std::string& temp() const { return temp_; }
  void commit();

 private:
  std::string path_, temp_;
  bool directory_, done_ = false;
};

}  // namespace lfd_interop

#endif  // LFD_INTEROP_DATA_H_
