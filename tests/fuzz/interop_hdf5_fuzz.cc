// libFuzzer target: the HDF5 importers (D4RL, Minari, robomimic) on files
// whose *structure* the input decides -- which keys exist, their shapes,
// groups in place of datasets, NaN and huge values, masks naming absent
// demos, lfd records cut short -- written with libhdf5 and read back.
// Raw bytes are not fed to libhdf5 itself: its own parser is not lfd's code
// to fix (docs/interop.md says what that means for untrusted files).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "formats.h"
#include "hdf5_io.h"
#include "interop_fuzz_util.h"

namespace {

struct Bytes {
  const uint8_t* p;
  size_t n;
  uint8_t next() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  size_t small(size_t limit) { return next() % (limit + 1); }
};

float value(Bytes& b) {
  switch (b.next() % 16) {
    case 0: return NAN;
    case 1: return INFINITY;
    case 2: return 3e38f;
    default: return static_cast<float>(static_cast<int8_t>(b.next())) / 8.0f;
  }
}

// A dataset `key` of about rows x width, or a group, or nothing.
void put(lfd_interop::H5Writer& w, Bytes& b, const std::string& key, size_t rows, size_t width) {
  const uint8_t how = b.next() % 8;
  if (how == 0) return;  // missing
  if (how == 1) {
    w.group(key);  // a group where a dataset belongs
    return;
  }
  if (how == 2) rows = b.small(6);  // ragged
  if (how == 3) width = b.small(4);
  std::vector<float> v(rows * std::max<size_t>(width, 1));
  for (float& x : v) x = value(b);
  if (how == 4 || width == 0)
    w.write(key, {v.size()}, v.data());
  else
    w.write(key, {rows, width}, v.data());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes b{data, size};
  const std::string path = "/tmp/lfd_interop_fuzz_" + std::to_string(getpid()) + ".hdf5";
  const uint8_t layout = b.next() % 3;
  try {
    {
      lfd_interop::H5Writer w(path);
      const size_t rows = 1 + b.small(8), od = 1 + b.small(3), ad = 1 + b.small(2);
      if (layout == 0) {
        for (const char* k : {"observations", "next_observations"}) put(w, b, k, rows, od);
        put(w, b, "actions", rows, ad);
        for (const char* k : {"rewards", "terminals", "timeouts"}) put(w, b, k, rows, 1);
      } else if (layout == 1) {
        const size_t eps = b.small(3);
        for (size_t e = 0; e < eps; ++e) {
          const std::string g = "episode_" + std::to_string(e);
          w.group(g);
          if (b.next() % 2) {
            put(w, b, g + "/observations/a", rows + 1, od);
            put(w, b, g + "/observations/b", rows + 1, 1);
          } else {
            put(w, b, g + "/observations", rows + 1, od);
          }
          put(w, b, g + "/actions", rows, ad);
          for (const char* k : {"/rewards", "/terminations", "/truncations", "/infos/success"})
            put(w, b, g + k, rows, 1);
        }
        if (b.next() % 2)
          w.attribute("/", "action_space",
                      std::string("{\"type\": \"Box\", \"low\": [-1, -Infinity], \"high\": [1, "
                                  "NaN], \"shape\": [2]}")
                          .substr(0, b.small(80)));
      } else {
        const size_t demos = b.small(3);
        w.group("data");
        for (size_t d = 0; d < demos; ++d) {
          const std::string g = "data/demo_" + std::to_string(d);
          w.group(g);
          put(w, b, g + "/obs/x", rows, od);
          put(w, b, g + "/obs/y", rows, 1);
          if (b.next() % 2) put(w, b, g + "/next_obs/x", rows, od);
          put(w, b, g + "/actions", rows, ad);
          put(w, b, g + "/rewards", rows, 1);
          put(w, b, g + "/dones", rows, 1);
        }
      }
      if (b.next() % 4 == 0) {
        const std::string rec = "{\"lfd_record\": 1, \"levels\": [0], \"end_flags\": [1]}";
        w.attribute("/", "lfd", rec.substr(0, b.small(rec.size())));
      }
      w.close();
    }
    lfd_interop::Data d;
    if (layout == 0) d = lfd_interop::read_d4rl(path);
    else if (layout == 1) d = lfd_interop::read_minari(path, {});
    else d = lfd_interop::read_robomimic(path, {}, {});
    lfd_interop::fuzz::check_consistent(d);
  } catch (const lfd_interop::Failure&) {
  }
  unlink(path.c_str());
  return 0;
}
