#include "hdf5_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace lfd_interop {

Quiet::Quiet() {
  H5Eget_auto2(H5E_DEFAULT, &fn_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}
Quiet::~Quiet() { H5Eset_auto2(H5E_DEFAULT, fn_, data_); }

Hid& Hid::operator=(Hid&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0 && close_) close_(id_);
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}
Hid::~Hid() {
  if (id_ >= 0 && close_) close_(id_);
}

size_t Array::row_size() const {
  size_t n = 1;
  for (size_t i = 1; i < shape.size(); ++i) n *= shape[i];
  return n;
}

namespace {

// Splits "a/b/c" into its non-empty parts.
std::vector<std::string> parts(const std::string& key) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= key.size()) {
    size_t slash = key.find('/', start);
    if (slash == std::string::npos) slash = key.size();
    if (slash > start) out.push_back(key.substr(start, slash - start));
    start = slash + 1;
  }
  return out;
}

Hid open_object(hid_t root, const std::string& key) {
  return Hid(H5Oopen(root, key.c_str(), H5P_DEFAULT), H5Oclose);
}

}  // namespace

H5Reader::H5Reader(const std::string& path) : path_(path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    fail(LFD_E_IO, "%s: cannot read it: %s", path.c_str(), std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail(LFD_E_IO, "%s is not a regular file", path.c_str());
  const htri_t is = H5Fis_hdf5(path.c_str());
  if (is <= 0)
    fail(LFD_E_FORMAT, "%s is not an HDF5 file (or is truncated: no HDF5 signature found)",
         path.c_str());
  file_ = Hid(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file_.ok())
    fail(LFD_E_FORMAT, "%s: HDF5 cannot open it (truncated or damaged)", path.c_str());
}

bool H5Reader::exists(const std::string& key) const {
  std::string prefix;
  for (const std::string& p : parts(key)) {
    prefix += "/" + p;
    if (H5Lexists(root(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

bool H5Reader::is_group(const std::string& key) const {
  if (key == "/" || key.empty()) return true;
  if (!exists(key)) return false;
  Hid o = open_object(root(), key);
  return o.ok() && H5Iget_type(o.get()) == H5I_GROUP;
}

std::vector<std::string> H5Reader::children(const std::string& group) const {
  if (!is_group(group))
    fail(LFD_E_FORMAT, "%s: '%s' is missing or not a group", path_.c_str(), group.c_str());
  Hid g(H5Gopen2(root(), group.c_str(), H5P_DEFAULT), H5Gclose);
  H5G_info_t info{};
  if (!g.ok() || H5Gget_info(g.get(), &info) < 0)
    fail(LFD_E_FORMAT, "%s: cannot list the group '%s'", path_.c_str(), group.c_str());
  std::vector<std::string> out;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t n = H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0,
                                         H5P_DEFAULT);
    if (n < 0) fail(LFD_E_FORMAT, "%s: cannot list the group '%s'", path_.c_str(), group.c_str());
    std::string name(static_cast<size_t>(n) + 1, '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, &name[0], name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<size_t>(n));
    out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

Array H5Reader::read(const std::string& key) const {
  const char* f = path_.c_str();
  if (!exists(key)) fail(LFD_E_FORMAT, "%s: the key '%s' is missing", f, key.c_str());
  Hid o = open_object(root(), key);
  if (!o.ok() || H5Iget_type(o.get()) != H5I_DATASET)
    fail(LFD_E_FORMAT, "%s: '%s' is not a dataset", f, key.c_str());
  Hid ds(H5Dopen2(root(), key.c_str(), H5P_DEFAULT), H5Dclose);
  Hid space(H5Dget_space(ds.get()), H5Sclose);
  Hid type(H5Dget_type(ds.get()), H5Tclose);
  if (!ds.ok() || !space.ok() || !type.ok())
    fail(LFD_E_FORMAT, "%s: cannot read '%s'", f, key.c_str());
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0 || rank > 8)
    fail(LFD_E_FORMAT, "%s: '%s' has an unreadable shape", f, key.c_str());
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  Array a;
  size_t total = 1;
  for (hsize_t d : dims) {
    a.shape.push_back(static_cast<size_t>(d));
    if (d != 0 && total > (size_t{1} << 34) / d)
      fail(LFD_E_FORMAT, "%s: '%s' is too large to import (more than 2^34 values)", f,
           key.c_str());
    total *= static_cast<size_t>(d);
  }
  const H5T_class_t cls = H5Tget_class(type.get());
  a.values.resize(total);
  if (total == 0) return a;
  herr_t rc = -1;
  if (cls == H5T_FLOAT || cls == H5T_INTEGER) {
    rc = H5Dread(ds.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.values.data());
  } else if (cls == H5T_ENUM && H5Tget_size(type.get()) == 1) {  // h5py's bool
    std::vector<int8_t> raw(total);
    rc = H5Dread(ds.get(), H5T_NATIVE_SCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data());
    if (rc < 0) {
      Hid native(H5Tget_native_type(type.get(), H5T_DIR_ASCEND), H5Tclose);
      rc = H5Dread(ds.get(), native.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data());
    }
    for (size_t i = 0; i < total; ++i) a.values[i] = raw[i] != 0 ? 1.0f : 0.0f;
  } else {
    fail(LFD_E_FORMAT, "%s: '%s' is not numeric (HDF5 type class %d)", f, key.c_str(),
         static_cast<int>(cls));
  }
  if (rc < 0)
    fail(LFD_E_FORMAT, "%s: the data of '%s' cannot be read (truncated or damaged)", f,
         key.c_str());
  return a;
}

bool H5Reader::attribute(const std::string& object, const std::string& name,
                         std::string* out) const {
  if (object != "/" && !exists(object)) return false;
  Hid o = open_object(root(), object);
  if (!o.ok() || H5Aexists(o.get(), name.c_str()) <= 0) return false;
  Hid attr(H5Aopen(o.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Hid type(H5Aget_type(attr.get()), H5Tclose);
  Hid space(H5Aget_space(attr.get()), H5Sclose);
  if (!attr.ok() || !type.ok() || H5Tget_class(type.get()) != H5T_STRING)
    fail(LFD_E_FORMAT, "%s: the attribute '%s' of '%s' is not a string", path_.c_str(),
         name.c_str(), object.c_str());
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    fail(LFD_E_FORMAT, "%s: the attribute '%s' of '%s' is not a single string", path_.c_str(),
         name.c_str(), object.c_str());
  if (H5Tis_variable_str(type.get()) > 0) {
    Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    char* s = nullptr;
    if (H5Aread(attr.get(), mem.get(), &s) < 0 || s == nullptr)
      fail(LFD_E_FORMAT, "%s: the attribute '%s' cannot be read", path_.c_str(), name.c_str());
    *out = s;
    H5free_memory(s);
  } else {
    const size_t n = H5Tget_size(type.get());
    if (n == 0 || n > (size_t{1} << 30))
      fail(LFD_E_FORMAT, "%s: the attribute '%s' has a bad size", path_.c_str(), name.c_str());
    std::string s(n, '\0');
    Hid mem(H5Tcopy(type.get()), H5Tclose);
    if (H5Aread(attr.get(), mem.get(), &s[0]) < 0)
      fail(LFD_E_FORMAT, "%s: the attribute '%s' cannot be read", path_.c_str(), name.c_str());
    s.resize(std::strlen(s.c_str()));
    *out = s;
  }
  return true;
}

std::vector<std::string> H5Reader::read_strings(const std::string& key) const {
  const char* f = path_.c_str();
  if (!exists(key)) fail(LFD_E_FORMAT, "%s: the key '%s' is missing", f, key.c_str());
  Hid ds(H5Dopen2(root(), key.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) fail(LFD_E_FORMAT, "%s: '%s' is not a dataset", f, key.c_str());
  Hid type(H5Dget_type(ds.get()), H5Tclose);
  Hid space(H5Dget_space(ds.get()), H5Sclose);
  if (H5Tget_class(type.get()) != H5T_STRING)
    fail(LFD_E_FORMAT, "%s: '%s' is not a list of strings", f, key.c_str());
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count < 0 || count > (1 << 24))
    fail(LFD_E_FORMAT, "%s: '%s' has a bad size", f, key.c_str());
  std::vector<std::string> out;
  if (H5Tis_variable_str(type.get()) > 0) {
    Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    std::vector<char*> ptrs(static_cast<size_t>(count), nullptr);
    if (count > 0 &&
        H5Dread(ds.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0)
      fail(LFD_E_FORMAT, "%s: '%s' cannot be read", f, key.c_str());
    for (char* p : ptrs) {
      out.push_back(p ? p : "");
      if (p) H5free_memory(p);
    }
  } else {
    const size_t width = H5Tget_size(type.get());
    if (width == 0 || width > 4096) fail(LFD_E_FORMAT, "%s: '%s' has a bad width", f, key.c_str());
    std::vector<char> buf(width * static_cast<size_t>(count) + 1, '\0');
    Hid mem(H5Tcopy(type.get()), H5Tclose);
    if (count > 0 && H5Dread(ds.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      fail(LFD_E_FORMAT, "%s: '%s' cannot be read", f, key.c_str());
    for (hssize_t i = 0; i < count; ++i) {
      const char* p = buf.data() + static_cast<size_t>(i) * width;
      out.push_back(std::string(p, strnlen(p, width)));
    }
  }
  return out;
}

H5Writer::H5Writer(const std::string& path) : path_(path) {
  file_ = Hid(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!file_.ok()) fail(LFD_E_IO, "%s: HDF5 cannot create the file", path.c_str());
}

namespace {
Hid intermediate_groups() {
  Hid lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  return lcpl;
}
}  // namespace

void H5Writer::write(const std::string& key, const std::vector<size_t>& shape,
                     const float* values) {
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  Hid space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Hid lcpl = intermediate_groups();
  Hid ds(H5Dcreate2(file_.get(), key.c_str(), H5T_IEEE_F32LE, space.get(), lcpl.get(),
                    H5P_DEFAULT, H5P_DEFAULT),
         H5Dclose);
  if (!ds.ok() || H5Dwrite(ds.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0)
    fail(LFD_E_IO, "%s: cannot write '%s'", path_.c_str(), key.c_str());
}

void H5Writer::write_bool(const std::string& key, const std::vector<uint8_t>& values) {
  // h5py's boolean: an 8-bit enum FALSE = 0, TRUE = 1.
  Hid type(H5Tenum_create(H5T_NATIVE_SCHAR), H5Tclose);
  int8_t f = 0, t = 1;
  H5Tenum_insert(type.get(), "FALSE", &f);
  H5Tenum_insert(type.get(), "TRUE", &t);
  hsize_t n = values.size();
  Hid space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Hid lcpl = intermediate_groups();
  Hid ds(H5Dcreate2(file_.get(), key.c_str(), type.get(), space.get(), lcpl.get(), H5P_DEFAULT,
                    H5P_DEFAULT),
         H5Dclose);
  std::vector<int8_t> raw(values.begin(), values.end());
  if (!ds.ok() || H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0)
    fail(LFD_E_IO, "%s: cannot write '%s'", path_.c_str(), key.c_str());
}

void H5Writer::write_int(const std::string& key, const std::vector<int64_t>& values) {
  hsize_t n = values.size();
  Hid space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Hid lcpl = intermediate_groups();
  Hid ds(H5Dcreate2(file_.get(), key.c_str(), H5T_STD_I64LE, space.get(), lcpl.get(),
                    H5P_DEFAULT, H5P_DEFAULT),
         H5Dclose);
  if (!ds.ok() ||
      H5Dwrite(ds.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    fail(LFD_E_IO, "%s: cannot write '%s'", path_.c_str(), key.c_str());
}

void H5Writer::group(const std::string& key) {
  Hid lcpl = intermediate_groups();
  Hid g(H5Gcreate2(file_.get(), key.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.ok()) fail(LFD_E_IO, "%s: cannot create the group '%s'", path_.c_str(), key.c_str());
}

void H5Writer::attribute(const std::string& object, const std::string& name,
                         const std::string& value) {
  Hid o(H5Oopen(file_.get(), object.c_str(), H5P_DEFAULT), H5Oclose);
  Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid attr(H5Acreate2(o.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  const char* p = value.c_str();
  if (!o.ok() || !attr.ok() || H5Awrite(attr.get(), type.get(), &p) < 0)
    fail(LFD_E_IO, "%s: cannot write the attribute '%s' of '%s'", path_.c_str(), name.c_str(),
         object.c_str());
}

void H5Writer::attribute_int(const std::string& object, const std::string& name, int64_t value) {
  Hid o(H5Oopen(file_.get(), object.c_str(), H5P_DEFAULT), H5Oclose);
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid attr(H5Acreate2(o.get(), name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT,
                      H5P_DEFAULT),
           H5Aclose);
  if (!o.ok() || !attr.ok() || H5Awrite(attr.get(), H5T_NATIVE_INT64, &value) < 0)
    fail(LFD_E_IO, "%s: cannot write the attribute '%s' of '%s'", path_.c_str(), name.c_str(),
         object.c_str());
}

void H5Writer::close() {
  if (!file_.ok()) return;
  const hid_t id = file_.get();
  if (H5Fflush(id, H5F_SCOPE_GLOBAL) < 0) fail(LFD_E_IO, "%s: cannot flush", path_.c_str());
  file_ = Hid();  // closes
}

}  // namespace lfd_interop
