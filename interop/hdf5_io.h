// A thin layer over the HDF5 C library for the importers and exporters:
// handles that close themselves, whole datasets read as float or bool
// arrays with their shapes, string attributes and string lists, and the
// writers. Every failure is a Failure naming the file and the key.
// HDF5's own error printing is switched off around each call (Quiet).
#ifndef LFD_INTEROP_HDF5_IO_H_
#define LFD_INTEROP_HDF5_IO_H_

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "data.h"

namespace lfd_interop {

// Turns HDF5's automatic error printing off for its lifetime (and puts
// back what the host had).
class Quiet {
 public:
  Quiet();
  ~Quiet();

 private:
  H5E_auto2_t fn_ = nullptr;
  void* data_ = nullptr;
};

class Hid {
 public:
  Hid() = default;
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Hid(Hid&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Hid& operator=(Hid&& o) noexcept;
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid();
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

struct Array {
  std::vector<size_t> shape;
  std::vector<float> values;  // row-major
  size_t rows() const { return shape.empty() ? 1 : shape[0]; }
  size_t row_size() const;    // product of shape[1:]
};

class H5Reader {
 public:
  // LFD_E_IO when the path cannot be read, LFD_E_FORMAT when it is not HDF5.
  explicit H5Reader(const std::string& path);
  const std::string& path() const { return path_; }
  hid_t root() const { return file_.get(); }

  bool exists(const std::string& key) const;  // a path of groups, '/'-separated
  bool is_group(const std::string& key) const;
  // Children of a group, sorted by name.
  std::vector<std::string> children(const std::string& group) const;
  // A numeric (or boolean) dataset as floats. LFD_E_FORMAT naming the key
  // when it is missing, not a dataset, or of a type that is not numeric.
  Array read(const std::string& key) const;
  // A string attribute of `object` ("/" = the file); false when absent.
  bool attribute(const std::string& object, const std::string& name, std::string* out) const;
  // A one-dimensional dataset of strings (fixed or variable length).
  std::vector<std::string> read_strings(const std::string& key) const;

 private:
  std::string path_;
  Quiet quiet_;
  Hid file_;
};

class H5Writer {
 public:
  explicit H5Writer(const std::string& path);  // creates (truncates) the file
  void write(const std::string& key, const std::vector<size_t>& shape, const float* values);
  void write_bool(const std::string& key, const std::vector<uint8_t>& values);
  void write_int(const std::string& key, const std::vector<int64_t>& values);
  void group(const std::string& key);
  void attribute(const std::string& object, const std::string& name, const std::string& value);
  void attribute_int(const std::string& object, const std::string& name, int64_t value);
  void close();  // flushes; LFD_E_IO on failure

 private:
  std::string path_;
  Quiet quiet_;
  Hid file_;
};

}  // namespace lfd_interop

#endif  // LFD_INTEROP_HDF5_IO_H_
