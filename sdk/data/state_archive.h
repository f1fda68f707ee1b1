// A learner's state described once, for both saving and loading.
//
// A learner writes one function, describe_state(StateArchive& ar), that names
// every piece of its state in order: counters, networks, optimizer states,
// RNG streams, normalizers, the state of nested learners and components. The
// same function fills a LearnerState (saving) or reads one back into a fresh
// learner (loading):
//
//   void describe_state(StateArchive& ar) {
//     ar.item("prepared", prepared_);
//     if (!prepared_) return;
//     if (ar.loading()) prepare();        // shapes come from the demonstrations
//     ar.network("pi", pi_);              // load: must have pi_'s architecture
//     ar.adam("adam", adam_);
//     ar.rng("rng", rng_);
//   }
//
// Loading checks every entry as it is read (present, of the right kind and
// size, networks of the expected architecture) and, at finish(), that no
// entry of the file was left undescribed; any problem is LFD_E_FORMAT naming
// the learner and the entry. Loading always goes into a fresh learner that is
// thrown away on failure (restore_learner), so a half-read state is never
// seen.
//
// Entries map onto LearnerState's typed slots: scalars are one-value u64
// entries (a double as its bit pattern, so NaN survives), vectors float,
// double or u64 entries, networks the named network list (in description
// order). pack() keeps several scalars in one u64 entry, the layout lfd 1.1
// used for counters; a new learner describes one scalar per key.
#ifndef LFD_SDK_DATA_STATE_ARCHIVE_H_
#define LFD_SDK_DATA_STATE_ARCHIVE_H_

#include <cstdint>
#include <cstring>
#include <memory>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "core/normalizer.h"
#include "core/rng.h"
#include "data/checkpoint.h"
#include "nn/adam.h"
#include "nn/mlp.h"

namespace lfd {

class StateArchive {
 public:
  static constexpr size_t kAnySize = SIZE_MAX;

  // Saving into *out (its other fields, e.g. algorithm and config, are the
  // caller's).
  static StateArchive saving(LearnerState* out);
  // Loading from `in`; `owner` names the learner in messages ("bc").
  static StateArchive loading(const LearnerState& in, const std::string& owner);

  bool loading() const { return in_ != nullptr; }
  bool saving() const { return out_ != nullptr; }

  // Scalars (one u64 value each).
  void item(const std::string& key, uint64_t& v);
  void item(const std::string& key, uint32_t& v);
  void item(const std::string& key, bool& v);
  void item(const std::string& key, double& v);  // bit pattern
  // Vectors; when loading, `size` (kAnySize: any) is the required length.
  void item(const std::string& key, std::vector<float>& v, size_t size = kAnySize);
  void item(const std::string& key, Eigen::VectorXf& v, size_t size = kAnySize);
  void item(const std::string& key, std::vector<double>& v, size_t size = kAnySize);
  void item(const std::string& key, std::vector<uint64_t>& v, size_t size = kAnySize);
  void item(const std::string& key, std::vector<uint32_t>& v, size_t size = kAnySize);
  void item(const std::string& key, std::string& v);
  // A matrix as a float entry of rows x cols values (column-major); loading
  // resizes m to rows x cols.
  void item(const std::string& key, Eigen::MatrixXf& m, Eigen::Index rows, Eigen::Index cols);

  // Scalars (uint64_t, uint32_t, bool, double) packed in one u64 entry.
  template <class... T>
  void pack(const std::string& key, T&... v) {
    std::vector<uint64_t> values;
    if (saving()) {
      values = {to_word(v)...};
      out_->u64s[prefix_ + key] = std::move(values);
      return;
    }
    const std::vector<uint64_t>& w = u64s_of(key, sizeof...(T));
    size_t i = 0;
    (from_word(w[i++], v), ...);
  }

  // A network stored under `key`. Loading: when `net` already has
  // parameters, the stored network must have its architecture (layer sizes,
  // activations, layer norm); an empty `net` takes the stored one.
  void network(const std::string& key, nn::Mlp& net);
  // Adam moments under key_m and key_v and its step count under key_t.
  // Loading: `adam` must already have the stored size.
  void adam(const std::string& key, nn::Adam& adam);
  // The same with the step count held by the caller (described elsewhere,
  // e.g. in a pack, before this call when loading).
  void adam(const std::string& key, nn::Adam& adam, uint64_t t);
  void rng(const std::string& key, Rng& rng);
  // A normalizer's exact state (a double entry). Loading: of dimension `dim`.
  void normalizer(const std::string& key, RunningNormalizer& n, uint32_t dim);
  // The demonstrations held. A nested archive shares its root's: saving
  // writes nothing, loading reads the root's.
  void datasets(std::vector<Dataset>& d);
  // Whether an entry of that key exists (any kind); for entries that only
  // some versions of a learner's layout have. Loading only.
  bool has(const std::string& key) const;

  // The entries described by `describe(StateArchive&)` under `prefix`: the
  // state of a nested learner or component ("bc.", "collector.").
  template <class F>
  void nested(const std::string& prefix, F&& describe) {
    StateArchive sub(*this, prefix);
    describe(sub);
  }

  // Loading: LFD_E_FORMAT naming the first entry of the state that nothing
  // described. Call once, on the root, after the learner's description.
  void finish() const;
  // Throws LFD_E_FORMAT "<owner> checkpoint: <message>".
  [[noreturn]] void reject(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));

 private:
  StateArchive() = default;
  StateArchive(const StateArchive& parent, const std::string& prefix);

  static uint64_t to_word(uint64_t v) { return v; }
  static uint64_t to_word(uint32_t v) { return v; }
  static uint64_t to_word(bool v) { return v ? 1u : 0u; }
  static uint64_t to_word(double v) {
    uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
  }
  void from_word(uint64_t w, uint64_t& v) const { v = w; }
  void from_word(uint64_t w, uint32_t& v) const;
  void from_word(uint64_t w, bool& v) const;
  void from_word(uint64_t w, double& v) const { std::memcpy(&v, &w, sizeof v); }

  const std::vector<uint64_t>& u64s_of(const std::string& key, size_t size) const;
  const std::vector<float>& floats_of(const std::string& key, size_t size) const;
  const std::vector<double>& doubles_of(const std::string& key, size_t size) const;
  const NetworkData& network_of(const std::string& key) const;
  void mark(const std::string& kind, const std::string& full_key) const;

  LearnerState* out_ = nullptr;
  const LearnerState* in_ = nullptr;
  std::string owner_, prefix_;
  bool nested_ = false;
  // Loading: the entries read so far ("u64s:key", ...), shared with nested archives.
  std::shared_ptr<std::set<std::string>> used_;
};

}  // namespace lfd

#endif  // LFD_SDK_DATA_STATE_ARCHIVE_H_
