#include "data/checks.h"

#include <cmath>

#include "core/error.h"

namespace lfd {

bool is_clean_text(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const size_t n = s.size();
  size_t i = 0;
  while (i < n) {
    const unsigned char c = p[i];
    if (c == 0) return false;
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t len = 0;
    uint32_t cp = 0;
    if ((c & 0xE0) == 0xC0) {
      len = 2;
      cp = c & 0x1Fu;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3;
      cp = c & 0x0Fu;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4;
      cp = c & 0x07u;
    } else {
      return false;
    }
    if (n - i < len) return false;
    for (size_t k = 1; k < len; ++k) {
      if ((p[i + k] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (p[i + k] & 0x3Fu);
    }
    // Overlong forms, surrogates and values above U+10FFFF are not UTF-8.
    static const uint32_t kMin[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

void check_text(const std::string& s, const char* what, size_t min_bytes, size_t max_bytes,
                lfd_status code) {
  if (s.size() < min_bytes || s.size() > max_bytes)
    fail(code, "%s has %zu bytes, expected %zu..%zu", what, s.size(), min_bytes, max_bytes);
  if (!is_clean_text(s)) fail(code, "%s is not valid UTF-8 text without NUL bytes", what);
}

void check_string_map(const std::map<std::string, std::string>& m, const char* what,
                      lfd_status code) {
  for (const auto& kv : m) {
    if (kv.first.empty() || kv.first.size() > kMaxKeyBytes || !is_clean_text(kv.first))
      fail(code, "%s has a key that is empty, longer than %zu bytes or not UTF-8 text", what,
           kMaxKeyBytes);
    if (kv.second.size() > kMaxValueBytes || !is_clean_text(kv.second))
      fail(code, "%s value of '%s' is longer than %zu bytes or not UTF-8 text", what,
           kv.first.c_str(), kMaxValueBytes);
  }
}

void check_bounds(const std::vector<float>& low, const std::vector<float>& high, uint32_t n,
                  const char* what, lfd_status code) {
  if (low.empty() && high.empty()) return;
  if (low.size() != n || high.size() != n)
    fail(code, "%s bounds have %zu low and %zu high values, expected %u each or none", what,
         low.size(), high.size(), n);
  for (uint32_t i = 0; i < n; ++i) {
    if (std::isnan(low[i]) || std::isnan(high[i]) || low[i] == INFINITY || high[i] == -INFINITY)
      fail(code, "%s bound %u is [%g, %g]", what, i, static_cast<double>(low[i]),
           static_cast<double>(high[i]));
    if (low[i] > high[i])
      fail(code, "%s bound %u has low %g above high %g", what, i, static_cast<double>(low[i]),
           static_cast<double>(high[i]));
  }
}

void check_action_space(const ActionSpace& s, const char* what, lfd_status code) {
  if (s.kind == LFD_SPACE_BOX) {
    if (s.dim == 0 || s.dim > kMaxDim)
      fail(code, "%s: box action space has %u dimensions, expected 1..%u", what, s.dim, kMaxDim);
    if (s.n != 0) fail(code, "%s: box action space has n = %u, expected 0", what, s.n);
    if (!s.low.empty() && s.low.size() != s.dim)
      fail(code, "%s: action lower bounds have %zu values, expected %u or none", what, s.low.size(),
           s.dim);
    if (!s.high.empty() && s.high.size() != s.dim)
      fail(code, "%s: action upper bounds have %zu values, expected %u or none", what,
           s.high.size(), s.dim);
    for (size_t i = 0; i < s.low.size(); ++i)
      if (std::isnan(s.low[i]) || s.low[i] == INFINITY)
        fail(code, "%s: action lower bound %zu is %g", what, i, static_cast<double>(s.low[i]));
    for (size_t i = 0; i < s.high.size(); ++i)
      if (std::isnan(s.high[i]) || s.high[i] == -INFINITY)
        fail(code, "%s: action upper bound %zu is %g", what, i, static_cast<double>(s.high[i]));
    if (s.low.size() == s.dim && s.high.size() == s.dim)
      for (size_t i = 0; i < s.dim; ++i)
        if (s.low[i] > s.high[i])
          fail(code, "%s: action bound %zu has low %g above high %g", what, i,
               static_cast<double>(s.low[i]), static_cast<double>(s.high[i]));
  } else if (s.kind == LFD_SPACE_DISCRETE) {
    if (s.dim != 1) fail(code, "%s: discrete action space has dim %u, expected 1", what, s.dim);
    if (s.n < 2 || s.n > kMaxDim)
      fail(code, "%s: discrete action space has %u choices, expected 2..%u", what, s.n, kMaxDim);
    if (!s.low.empty() || !s.high.empty()) fail(code, "%s: discrete action space has bounds", what);
  } else {
    fail(code, "%s: action space kind %u is unknown (expected %u box or %u discrete)", what, s.kind,
         LFD_SPACE_BOX, LFD_SPACE_DISCRETE);
  }
}

void check_fields(const std::vector<ObsField>& fields, uint32_t obs_dim, const char* what,
                  lfd_status code) {
  try {
    validate_fields(fields, obs_dim, /*strict_names=*/false);  // files keep their names
  } catch (const Error& e) {
    throw Error(code, strformat("%s: %s", what, e.what()));
  }
  for (const auto& f : fields)
    if (!is_clean_text(f.name)) fail(code, "%s: a field name is not UTF-8 text", what);
}

}  // namespace lfd
