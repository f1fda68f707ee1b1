// The readers and writers of each format (docs/interop.md has the mapping
// of each). Readers return a Data whose `levels_given` says whether the file
// ranked its episodes; writers take the whole dataset.
#ifndef LFD_INTEROP_FORMATS_H_
#define LFD_INTEROP_FORMATS_H_

#include <string>
#include <vector>

#include "data.h"
#include "hdf5_io.h"

namespace lfd_interop {

// D4RL's flat arrays, from HDF5 or NPZ: one row per step.
struct Flat {
  Array observations, actions, rewards, terminals, timeouts, next_observations;
  bool has_timeouts = false, has_next = false;
  std::string record;  // the lfd record, "" when absent
};
Data flat_to_data(const Flat& f, const std::string& where);
Flat data_to_flat(const Data& d);

Data read_d4rl(const std::string& path);
void write_d4rl(const Data& d, const std::string& path);

Data read_minari(const std::string& path, const std::vector<std::string>& obs_keys);
void write_minari(const Data& d, const std::string& dir);

Data read_robomimic(const std::string& path, const std::vector<std::string>& obs_keys,
                    const std::vector<std::string>& masks);

Data read_npz(const std::string& path);
Data read_npz_bytes(const std::string& bytes, const std::string& where);  // fuzzed
void write_npz(const Data& d, const std::string& path);

Data read_csv(const std::string& path);
Data read_csv_text(const std::string& text, const std::string& where);  // fuzzed
void write_csv(const Data& d, const std::string& path);

// Joins observation keys: `keys` in the given order, or every key sorted.
std::vector<std::string> choose_keys(const std::vector<std::string>& available,
                                     const std::vector<std::string>& wanted,
                                     const std::string& where, const std::string& group);

}  // namespace lfd_interop

#endif  // LFD_INTEROP_FORMATS_H_
