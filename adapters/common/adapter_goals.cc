#include "adapter_goals.h"

#include <cmath>

#include "adapter_error.h"
#include "adapter_text.h"

namespace lfd_adapter {

namespace {

[[noreturn]] void bad(const std::string& where, const std::string& msg) {
  throw AdapterError(LFD_E_FORMAT, where + ": " + msg);
}

double number(const std::string& tok, const std::string& where, const char* what) {
  double v = 0;
  if (!parse_finite(tok, &v))
    bad(where, format("%s '%s' is not a finite number", what, tok.c_str()));
  return v;
}

}  // namespace

bool is_axes(const std::string& s) {
  if (s.empty() || s.size() > 3) return false;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != 'x' && s[i] != 'y' && s[i] != 'z') return false;
    if (s.find(s[i]) != i) return false;  // repeated
  }
  return true;
}

Axes parse_axes(const std::string& s) {
  Axes a;
  a.n = static_cast<int>(s.size());
  for (int i = 0; i < a.n; ++i) a.axis[i] = s[i] - 'x';
  return a;
}

std::string axes_text(const Axes& a) {
  std::string s;
  for (int i = 0; i < a.n; ++i) s += static_cast<char>('x' + a.axis[i]);
  return s;
}

bool Goals::is_ref(const std::string& tok) {
  return tok.compare(0, 5, "goal:") == 0 || tok.compare(0, 6, "const:") == 0;
}

std::string Goals::names() const {
  std::string s;
  for (const Item& it : items_)
    s += (s.empty() ? "" : ", ") + std::string(it.constant ? "const:" : "goal:") + it.name;
  return s.empty() ? "none is declared" : "declared: " + s;
}

void Goals::parse(const std::vector<std::string>& tok, const std::string& where) {
  const bool constant = tok[0] == "const";
  const char* usage = constant ? "expected 'const NAME V...' (1 to 16 values)"
                               : "expected 'goal NAME V...' or 'goal NAME uniform LO HI ...' "
                                 "(1 to 16 values)";
  if (tok.size() < 3) bad(where, usage);
  Item it;
  it.name = tok[1];
  it.constant = constant;
  if (it.name.empty() || it.name.size() >= LFD_NAME_MAX || it.name.find(':') != std::string::npos)
    bad(where, format("'%s' is not a usable name (1 to %d bytes, no ':')", it.name.c_str(),
                      LFD_NAME_MAX - 1));
  for (const Item& o : items_)
    if (o.name == it.name)
      bad(where, format("the name '%s' is already declared (as %s:%s)", it.name.c_str(),
                        o.constant ? "const" : "goal", o.name.c_str()));
  if (!constant && tok[2] == "uniform") {
    const size_t n = tok.size() - 3;
    if (n == 0 || n % 2 != 0 || n / 2 > kMaxGoalValues)
      bad(where, format("'goal %s uniform' needs pairs LO HI, 1 to %u of them; got %zu numbers",
                        it.name.c_str(), kMaxGoalValues, n));
    it.uniform = true;
    for (size_t k = 0; k < n / 2; ++k) {
      const double lo = number(tok[3 + 2 * k], where, "LO");
      const double hi = number(tok[4 + 2 * k], where, "HI");
      if (!(lo <= hi)) bad(where, format("value %zu: LO %g is above HI %g", k, lo, hi));
      it.lo.push_back(lo);
      it.hi.push_back(hi);
      it.value.push_back(0.5 * (lo + hi));  // until the first reset draws one
    }
  } else {
    const size_t n = tok.size() - 2;
    if (n > kMaxGoalValues) bad(where, usage);
    for (size_t k = 0; k < n; ++k) it.value.push_back(number(tok[2 + k], where, "value"));
  }
  items_.push_back(std::move(it));
}

int Goals::find_ref(const std::string& tok, const std::string& where) const {
  if (!is_ref(tok)) return -1;
  const bool constant = tok[0] == 'c';
  const std::string name = tok.substr(constant ? 6 : 5);
  for (size_t i = 0; i < items_.size(); ++i) {
    if (items_[i].name != name) continue;
    if (items_[i].constant != constant)
      bad(where, format("'%s' is declared as %s:%s", tok.c_str(),
                        items_[i].constant ? "const" : "goal", name.c_str()));
    return static_cast<int>(i);
  }
  bad(where, format("'%s' is not declared (declare it on an earlier line with '%s %s ...'); %s",
                    tok.c_str(), constant ? "const" : "goal", name.c_str(), names().c_str()));
}

void Goals::check_point(size_t i, const Axes& axes, const std::string& where) const {
  const uint32_t n = size(i);
  if (n != 3 && n != static_cast<uint32_t>(axes.n))
    bad(where, format("%s:%s has %u values; as a point it needs 3 (x y z) or one per axis "
                      "selected (%d for '%s')",
                      items_[i].constant ? "const" : "goal", name(i).c_str(), n, axes.n,
                      axes_text(axes).c_str()));
}

void Goals::point(size_t i, const Axes& axes, double* out) const {
  const double* v = value(i);
  if (size(i) == 3) {
    for (int k = 0; k < axes.n; ++k) out[k] = v[axes.axis[k]];
  } else {
    for (int k = 0; k < axes.n; ++k) out[k] = v[k];
  }
}

void Goals::sample(Rng& rng) {
  for (Item& it : items_)
    if (it.uniform)
      for (size_t k = 0; k < it.value.size(); ++k) it.value[k] = rng.uniform(it.lo[k], it.hi[k]);
}

void Goals::set(const char* name, const double* values, uint32_t n) {
  if (name == nullptr) raise(LFD_E_INVALID_ARGUMENT, "argument 'name' is NULL");
  if (values == nullptr) raise(LFD_E_INVALID_ARGUMENT, "argument 'values' is NULL");
  Item* found = nullptr;
  for (Item& it : items_)
    if (it.name == name) found = &it;
  if (found == nullptr) {
    std::string goals;
    for (const Item& it : items_)
      if (!it.constant) goals += (goals.empty() ? "" : ", ") + it.name;
    raise(LFD_E_NOT_FOUND, "the mapping has no goal named '%s'; its goals: %s", name,
          goals.empty() ? "none (declare one with 'goal NAME ...')" : goals.c_str());
  }
  if (found->constant)
    raise(LFD_E_UNSUPPORTED, "'%s' is a constant (const %s); only goals can be set", name, name);
  if (n != found->value.size())
    raise(LFD_E_DIMENSION, "goal '%s' has %zu values; %u given", name, found->value.size(), n);
  for (uint32_t k = 0; k < n; ++k)
    if (!std::isfinite(values[k]))
      raise(LFD_E_NUMERIC, "values[%u] is %g; every goal value must be finite", k, values[k]);
  found->value.assign(values, values + n);
}

uint32_t Goals::state_dim() const {
  uint32_t n = 0;
  for (const Item& it : items_)
    if (!it.constant) n += static_cast<uint32_t>(it.value.size());
  return n;
}

void Goals::get_state(double* out) const {
  for (const Item& it : items_)
    if (!it.constant)
      for (double v : it.value) *out++ = v;
}

void Goals::set_state(const double* in) {
  const uint32_t n = state_dim();
  for (uint32_t k = 0; k < n; ++k)
    if (!std::isfinite(in[k]))
      raise(LFD_E_NUMERIC, "state: goal value %u is %g; expected a finite number", k, in[k]);
  for (Item& it : items_)
    if (!it.constant)
      for (double& v : it.value) v = *in++;
}

void SuccessHold::parse(const std::vector<std::string>& tok, const std::string& where) {
  if (tok.size() != 2) bad(where, "expected 'success_hold STEPS'");
  if (seen_) bad(where, "success_hold is given twice");
  long v = 0;
  if (!parse_long(tok[1], &v) || v < 1 || v > 100000000)
    bad(where, format("success_hold '%s' is not an integer in [1, 100000000]", tok[1].c_str()));
  steps_ = static_cast<uint32_t>(v);
  seen_ = true;
}

void SuccessHold::get_state(double* out) const { out[0] = streak_; }

void SuccessHold::set_state(const double* in) {
  const double s = in[0];
  if (!(s >= 0 && s <= steps_) || s != std::floor(s))
    raise(LFD_E_INVALID_ARGUMENT, "state: the success streak is %g; expected an integer in 0..%u",
          s, steps_);
  streak_ = static_cast<uint32_t>(s);
}

}  // namespace lfd_adapter
