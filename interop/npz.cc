// numpy's .npz: a zip archive of .npy arrays (stored, or deflated by
// savez_compressed), with D4RL's key names and the lfd record as a uint8
// array "lfd". The zip and npy readers are written for exactly what numpy
// writes and refuse anything else with a message.
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>

#include "formats.h"

namespace lfd_interop {

namespace {

uint32_t u16(const std::string& b, size_t at) {
  return static_cast<uint8_t>(b[at]) | (static_cast<uint8_t>(b[at + 1]) << 8);
}
uint32_t u32(const std::string& b, size_t at) {
  return u16(b, at) | (u16(b, at + 2) << 16);
}

// name -> raw .npy bytes
std::map<std::string, std::string> read_zip(const std::string& bytes, const std::string& where) {
  const size_t n = bytes.size();
  if (n < 22) fail(LFD_E_FORMAT, "%s is not an npz file (too short for a zip archive)", where.c_str());
  size_t eocd = std::string::npos;
  for (size_t i = n - 22 + 1; i-- > 0 && n - i <= 22 + 65535;)
    if (u32(bytes, i) == 0x06054b50) {
      eocd = i;
      break;
    }
  if (eocd == std::string::npos)
    fail(LFD_E_FORMAT, "%s is not an npz file (no zip end record; truncated?)", where.c_str());
  const uint32_t count = u16(bytes, eocd + 10);
  const uint32_t cd_size = u32(bytes, eocd + 12), cd_off = u32(bytes, eocd + 16);
  if (cd_off == 0xffffffffu || count == 0xffff)
    fail(LFD_E_FORMAT, "%s: zip64 archives (above 4 GiB) are not read", where.c_str());
  if (size_t{cd_off} + cd_size > eocd)
    fail(LFD_E_FORMAT, "%s: the zip directory lies outside the file (truncated?)", where.c_str());
  std::map<std::string, std::string> out;
  size_t p = cd_off;
  for (uint32_t k = 0; k < count; ++k) {
    if (p + 46 > eocd || u32(bytes, p) != 0x02014b50)
      fail(LFD_E_FORMAT, "%s: zip directory entry %u is damaged", where.c_str(), k);
    const uint32_t method = u16(bytes, p + 10), crc = u32(bytes, p + 16);
    const uint32_t csize = u32(bytes, p + 20), usize = u32(bytes, p + 24);
    const uint32_t name_len = u16(bytes, p + 28), extra = u16(bytes, p + 30),
                   comment = u16(bytes, p + 32);
    const uint32_t local = u32(bytes, p + 42);
    if (p + 46 + name_len > eocd)
      fail(LFD_E_FORMAT, "%s: zip directory entry %u is damaged", where.c_str(), k);
    const std::string name = bytes.substr(p + 46, name_len);
    p += 46 + name_len + extra + comment;
    if (csize == 0xffffffffu || usize == 0xffffffffu || local == 0xffffffffu)
      fail(LFD_E_FORMAT, "%s: '%s' needs zip64, which is not read", where.c_str(), name.c_str());
    if (size_t{local} + 30 > n || u32(bytes, local) != 0x04034b50)
      fail(LFD_E_FORMAT, "%s: the zip entry '%s' is damaged", where.c_str(), name.c_str());
    const size_t data = size_t{local} + 30 + u16(bytes, local + 26) + u16(bytes, local + 28);
    if (data + csize > n)
      fail(LFD_E_FORMAT, "%s: the zip entry '%s' is truncated", where.c_str(), name.c_str());
    std::string raw;
    if (method == 0) {
      if (csize != usize)
        fail(LFD_E_FORMAT, "%s: the zip entry '%s' has inconsistent sizes", where.c_str(),
             name.c_str());
      raw = bytes.substr(data, csize);
    } else if (method == 8) {
      // Deflate expands at most about 1032:1; a larger claim is a damaged
      // (or hostile) header, refused before anything is allocated.
      if (usize > (1u << 31) || uint64_t{usize} > uint64_t{csize} * 1032 + 64)
        fail(LFD_E_FORMAT, "%s: the zip entry '%s' claims %u bytes from %u compressed ones "
             "(damaged)", where.c_str(), name.c_str(), usize, csize);
      raw.resize(usize);
      z_stream z{};
      if (inflateInit2(&z, -MAX_WBITS) != Z_OK)
        fail(LFD_E_OUT_OF_MEMORY, "%s: zlib cannot start", where.c_str());
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + data));
      z.avail_in = csize;
      z.next_out = reinterpret_cast<Bytef*>(&raw[0]);
      z.avail_out = usize;
      const int rc = inflate(&z, Z_FINISH);
      const uLong produced = z.total_out;
      inflateEnd(&z);
      if (rc != Z_STREAM_END || produced != usize)
        fail(LFD_E_FORMAT, "%s: the zip entry '%s' does not inflate (damaged)", where.c_str(),
             name.c_str());
    } else {
      fail(LFD_E_FORMAT, "%s: the zip entry '%s' uses compression method %u; numpy writes 0 or 8",
           where.c_str(), name.c_str(), method);
    }
    if (crc32(0L, reinterpret_cast<const Bytef*>(raw.data()), static_cast<uInt>(raw.size())) != crc)
      fail(LFD_E_FORMAT, "%s: the zip entry '%s' fails its CRC (damaged)", where.c_str(),
           name.c_str());
    out[name] = std::move(raw);
  }
  return out;
}

// One .npy array: little-endian float/int/bool, C order.
Array parse_npy(const std::string& b, const std::string& where, const std::string& key) {
  const char* k = key.c_str();
  if (b.size() < 10 || b.compare(0, 6, "\x93NUMPY") != 0)
    fail(LFD_E_FORMAT, "%s: '%s' is not a .npy array", where.c_str(), k);
  const int major = static_cast<uint8_t>(b[6]);
  size_t hlen, hstart;
  if (major == 1) {
    hlen = u16(b, 8);
    hstart = 10;
  } else if ((major == 2 || major == 3) && b.size() >= 12) {
    hlen = u32(b, 8);
    hstart = 12;
  } else {
    fail(LFD_E_FORMAT, "%s: '%s' has .npy version %d", where.c_str(), k, major);
  }
  if (hstart + hlen > b.size())
    fail(LFD_E_FORMAT, "%s: '%s' has a truncated .npy header", where.c_str(), k);
  const std::string h = b.substr(hstart, hlen);
  auto value_of = [&](const char* name) {
    const size_t at = h.find(std::string("'") + name + "'");
    if (at == std::string::npos)
      fail(LFD_E_FORMAT, "%s: '%s' has no %s in its .npy header", where.c_str(), k, name);
    size_t v = h.find(':', at);
    if (v == std::string::npos)
      fail(LFD_E_FORMAT, "%s: '%s' has a malformed .npy header", where.c_str(), k);
    ++v;
    while (v < h.size() && h[v] == ' ') ++v;
    return v;
  };
  size_t v = value_of("descr");
  if (v >= h.size() || h[v] != '\'')
    fail(LFD_E_FORMAT, "%s: '%s' has a structured dtype; lfd reads plain arrays", where.c_str(), k);
  const size_t end = h.find('\'', v + 1);
  if (end == std::string::npos)
    fail(LFD_E_FORMAT, "%s: '%s' has a malformed .npy header", where.c_str(), k);
  const std::string descr = h.substr(v + 1, end - v - 1);
  v = value_of("fortran_order");
  if (h.compare(v, 4, "True") == 0)
    fail(LFD_E_FORMAT, "%s: '%s' is in Fortran order; save it C-contiguous", where.c_str(), k);
  v = value_of("shape");
  if (v >= h.size() || h[v] != '(')
    fail(LFD_E_FORMAT, "%s: '%s' has a malformed shape", where.c_str(), k);
  Array a;
  size_t total = 1;
  const size_t close = h.find(')', v);
  if (close == std::string::npos)
    fail(LFD_E_FORMAT, "%s: '%s' has a malformed shape", where.c_str(), k);
  std::string dims = h.substr(v + 1, close - v - 1);
  std::stringstream ss(dims);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t i = 0;
    while (i < item.size() && item[i] == ' ') ++i;
    if (i == item.size()) continue;
    char* e = nullptr;
    const unsigned long long dim = std::strtoull(item.c_str() + i, &e, 10);
    if (e == item.c_str() + i || dim > (1ull << 34) || (dim != 0 && total > (1ull << 34) / dim))
      fail(LFD_E_FORMAT, "%s: '%s' has a bad shape '(%s)'", where.c_str(), k, dims.c_str());
    a.shape.push_back(static_cast<size_t>(dim));
    total *= static_cast<size_t>(dim);
  }
  size_t width;
  char kind;
  if (descr.size() >= 3 && (descr[0] == '<' || descr[0] == '|' || descr[0] == '=')) {
    kind = descr[1];
    width = std::strtoul(descr.c_str() + 2, nullptr, 10);
  } else {
    fail(LFD_E_FORMAT, "%s: '%s' has dtype '%s'; lfd reads little-endian numbers", where.c_str(),
         k, descr.c_str());
  }
  const bool ok = (kind == 'f' && (width == 4 || width == 8)) ||
                  ((kind == 'i' || kind == 'u') && (width == 1 || width == 2 || width == 4 ||
                                                     width == 8)) ||
                  (kind == 'b' && width == 1);
  if (!ok)
    fail(LFD_E_FORMAT, "%s: '%s' has dtype '%s'; lfd reads float, int, uint and bool",
         where.c_str(), k, descr.c_str());
  const size_t data = hstart + hlen;
  if (b.size() - data != total * width)
    fail(LFD_E_FORMAT, "%s: '%s' holds %zu bytes of data; its shape needs %zu (truncated?)",
         where.c_str(), k, b.size() - data, total * width);
  a.values.resize(total);
  const char* p = b.data() + data;
  for (size_t i = 0; i < total; ++i, p += width) {
    double x = 0;
    if (kind == 'f' && width == 4) { float f; std::memcpy(&f, p, 4); x = f; }
    else if (kind == 'f') { std::memcpy(&x, p, 8); }
    else if (kind == 'b' || kind == 'u') {
      uint64_t u = 0; std::memcpy(&u, p, width); x = static_cast<double>(u);
    } else {
      int64_t s = 0; std::memcpy(&s, p, width);
      const int shift = static_cast<int>(64 - 8 * width);
      s = static_cast<int64_t>(static_cast<uint64_t>(s) << shift) >> shift;  // sign-extend
      x = static_cast<double>(s);
    }
    a.values[i] = static_cast<float>(x);  // exact for float32 (read as double above)
  }
  return a;
}

std::string npy(const std::vector<size_t>& shape, const char* descr, const void* data,
                size_t bytes) {
  std::string dims;
  for (size_t d : shape) dims += std::to_string(d) + ",";
  if (shape.size() > 1) dims.pop_back();
  std::string h = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" +
                  dims + "), }";
  while ((10 + h.size() + 1) % 64 != 0) h += ' ';
  h += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(h.size() & 0xff);
  out += static_cast<char>(h.size() >> 8);
  out += h;
  out.append(static_cast<const char*>(data), bytes);
  return out;
}

void put16(std::string& s, uint32_t v) {
  s += static_cast<char>(v & 0xff);
  s += static_cast<char>((v >> 8) & 0xff);
}
void put32(std::string& s, uint32_t v) {
  put16(s, v & 0xffff);
  put16(s, v >> 16);
}

std::string zip(const std::vector<std::pair<std::string, std::string>>& files,
                const std::string& where) {
  std::string out, dir;
  for (const auto& f : files) {
    if (f.second.size() >= 0xffffffffu || out.size() >= 0xffffffffu)
      fail(LFD_E_UNSUPPORTED, "%s: the dataset is above 4 GiB, which needs zip64 (not written)",
           where.c_str());
    const uint32_t crc = crc32(0L, reinterpret_cast<const Bytef*>(f.second.data()),
                               static_cast<uInt>(f.second.size()));
    const uint32_t offset = static_cast<uint32_t>(out.size());
    const uint32_t size = static_cast<uint32_t>(f.second.size());
    put32(out, 0x04034b50); put16(out, 20); put16(out, 0); put16(out, 0);
    put16(out, 0); put16(out, 0x21);  // time, date: 1980-01-01
    put32(out, crc); put32(out, size); put32(out, size);
    put16(out, static_cast<uint32_t>(f.first.size())); put16(out, 0);
    out += f.first;
    out += f.second;
    put32(dir, 0x02014b50); put16(dir, 20); put16(dir, 20); put16(dir, 0); put16(dir, 0);
    put16(dir, 0); put16(dir, 0x21);
    put32(dir, crc); put32(dir, size); put32(dir, size);
    put16(dir, static_cast<uint32_t>(f.first.size())); put16(dir, 0); put16(dir, 0);
    put16(dir, 0); put16(dir, 0); put32(dir, 0); put32(dir, offset);
    dir += f.first;
  }
  const uint32_t dir_off = static_cast<uint32_t>(out.size());
  out += dir;
  put32(out, 0x06054b50); put16(out, 0); put16(out, 0);
  put16(out, static_cast<uint32_t>(files.size())); put16(out, static_cast<uint32_t>(files.size()));
  put32(out, static_cast<uint32_t>(dir.size())); put32(out, dir_off); put16(out, 0);
  return out;
}

}  // namespace

Data read_npz_bytes(const std::string& bytes, const std::string& where) {
  std::map<std::string, std::string> entries = read_zip(bytes, where);
  auto get = [&](const char* key, bool required, Array* out) {
    auto it = entries.find(std::string(key) + ".npy");
    if (it == entries.end()) {
      if (required) fail(LFD_E_FORMAT, "%s: the key '%s' is missing", where.c_str(), key);
      return false;
    }
    *out = parse_npy(it->second, where, key);
    return true;
  };
  Flat f;
  get("observations", true, &f.observations);
  get("actions", true, &f.actions);
  get("rewards", true, &f.rewards);
  get("terminals", true, &f.terminals);
  f.has_timeouts = get("timeouts", false, &f.timeouts);
  f.has_next = get("next_observations", false, &f.next_observations);
  Array record;
  if (get("lfd", false, &record)) {
    for (float c : record.values) f.record += static_cast<char>(static_cast<uint8_t>(c));
  }
  return flat_to_data(f, where);
}

Data read_npz(const std::string& path) { return read_npz_bytes(read_whole_file(path), path); }

void write_npz(const Data& d, const std::string& path) {
  const Flat f = data_to_flat(d);
  auto arr = [](const Array& a) {
    return npy(a.shape, "<f4", a.values.data(), a.values.size() * sizeof(float));
  };
  auto flags = [](const Array& a) {
    std::string b;
    for (float v : a.values) b += static_cast<char>(v != 0.0f ? 1 : 0);
    return npy(a.shape, "|b1", b.data(), b.size());
  };
  std::vector<std::pair<std::string, std::string>> files = {
      {"observations.npy", arr(f.observations)},
      {"next_observations.npy", arr(f.next_observations)},
      {"actions.npy", arr(f.actions)},
      {"rewards.npy", arr(f.rewards)},
      {"terminals.npy", flags(f.terminals)},
      {"timeouts.npy", flags(f.timeouts)},
      {"lfd.npy", npy({f.record.size()}, "|u1", f.record.data(), f.record.size())}};
  const std::string bytes = zip(files, path);
  AtomicOutput out(path);
  std::FILE* fp = std::fopen(out.temp().c_str(), "wb");
  if (fp == nullptr) fail(LFD_E_IO, "%s: cannot write: %s", path.c_str(), std::strerror(errno));
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), fp) == bytes.size();
  if (std::fclose(fp) != 0 || !ok) fail(LFD_E_IO, "%s: cannot write (disk full?)", path.c_str());
  out.commit();
}

}  // namespace lfd_interop
