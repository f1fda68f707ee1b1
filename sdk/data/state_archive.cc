#include "data/state_archive.h"

#include <cstdarg>

#include "core/error.h"

namespace lfd {
namespace {

// Same layer sizes, activations and layer norm.
bool same_architecture(const NetworkData& a, const NetworkData& b) {
  if (a.layers.size() != b.layers.size()) return false;
  for (size_t i = 0; i < a.layers.size(); ++i) {
    const LayerData &x = a.layers[i], &y = b.layers[i];
    if (x.in != y.in || x.out != y.out || x.activation != y.activation ||
        x.layer_norm != y.layer_norm)
      return false;
  }
  return true;
}

std::string describe_architecture(const NetworkData& d) {
  std::string s = std::to_string(d.input_dim());
  for (const LayerData& l : d.layers) s += "-" + std::to_string(l.out);
  return s;
}

}  // namespace

StateArchive StateArchive::saving(LearnerState* out) {
  StateArchive a;
  a.out_ = out;
  return a;
}

StateArchive StateArchive::loading(const LearnerState& in, const std::string& owner) {
  StateArchive a;
  a.in_ = &in;
  a.owner_ = owner;
  a.used_ = std::make_shared<std::set<std::string>>();
  return a;
}

StateArchive::StateArchive(const StateArchive& parent, const std::string& prefix)
    : out_(parent.out_),
      in_(parent.in_),
      owner_(parent.owner_),
      prefix_(parent.prefix_ + prefix),
      nested_(true),
      used_(parent.used_) {}

void StateArchive::reject(const char* fmt, ...) const {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  fail(LFD_E_FORMAT, "%s checkpoint: %s", owner_.c_str(), buf);
}

void StateArchive::mark(const std::string& kind, const std::string& full_key) const {
  used_->insert(kind + ":" + full_key);
}

const std::vector<uint64_t>& StateArchive::u64s_of(const std::string& key, size_t size) const {
  const std::string k = prefix_ + key;
  auto it = in_->u64s.find(k);
  if (it == in_->u64s.end()) reject("lacks the integer entry '%s'", k.c_str());
  if (size != kAnySize && it->second.size() != size)
    reject("entry '%s' has %zu values, expected %zu", k.c_str(), it->second.size(), size);
  mark("u64s", k);
  return it->second;
}

const std::vector<float>& StateArchive::floats_of(const std::string& key, size_t size) const {
  const std::string k = prefix_ + key;
  auto it = in_->floats.find(k);
  if (it == in_->floats.end()) reject("lacks the float entry '%s'", k.c_str());
  if (size != kAnySize && it->second.size() != size)
    reject("entry '%s' has %zu values, expected %zu", k.c_str(), it->second.size(), size);
  mark("floats", k);
  return it->second;
}

const std::vector<double>& StateArchive::doubles_of(const std::string& key, size_t size) const {
  const std::string k = prefix_ + key;
  auto it = in_->doubles.find(k);
  if (it == in_->doubles.end()) reject("lacks the double entry '%s'", k.c_str());
  if (size != kAnySize && it->second.size() != size)
    reject("entry '%s' has %zu values, expected %zu", k.c_str(), it->second.size(), size);
  mark("doubles", k);
  return it->second;
}

const NetworkData& StateArchive::network_of(const std::string& key) const {
  const std::string k = prefix_ + key;
  const NetworkData* found = nullptr;
  for (const NetworkData& nd : in_->networks)
    if (nd.name == k) {
      if (found) reject("holds two networks named '%s'", k.c_str());
      found = &nd;
    }
  if (!found) reject("lacks the network '%s'", k.c_str());
  mark("networks", k);
  return *found;
}

void StateArchive::from_word(uint64_t w, uint32_t& v) const {
  if (w > UINT32_MAX) reject("a 32-bit counter holds %llu", static_cast<unsigned long long>(w));
  v = static_cast<uint32_t>(w);
}

void StateArchive::from_word(uint64_t w, bool& v) const {
  if (w > 1) reject("a flag holds %llu (0 or 1 expected)", static_cast<unsigned long long>(w));
  v = w != 0;
}

void StateArchive::item(const std::string& key, uint64_t& v) {
  if (saving()) {
    out_->u64s[prefix_ + key] = {v};
    return;
  }
  from_word(u64s_of(key, 1)[0], v);
}

void StateArchive::item(const std::string& key, uint32_t& v) {
  if (saving()) {
    out_->u64s[prefix_ + key] = {v};
    return;
  }
  from_word(u64s_of(key, 1)[0], v);
}

void StateArchive::item(const std::string& key, bool& v) {
  if (saving()) {
    out_->u64s[prefix_ + key] = {to_word(v)};
    return;
  }
  from_word(u64s_of(key, 1)[0], v);
}

void StateArchive::item(const std::string& key, double& v) {
  if (saving()) {
    out_->u64s[prefix_ + key] = {to_word(v)};
    return;
  }
  from_word(u64s_of(key, 1)[0], v);
}

void StateArchive::item(const std::string& key, std::vector<float>& v, size_t size) {
  if (saving()) {
    out_->floats[prefix_ + key] = v;
    return;
  }
  v = floats_of(key, size);
}

void StateArchive::item(const std::string& key, Eigen::VectorXf& v, size_t size) {
  if (saving()) {
    out_->floats[prefix_ + key].assign(v.data(), v.data() + v.size());
    return;
  }
  const std::vector<float>& f = floats_of(key, size);
  v = Eigen::Map<const Eigen::VectorXf>(f.data(), static_cast<Eigen::Index>(f.size()));
}

void StateArchive::item(const std::string& key, std::vector<double>& v, size_t size) {
  if (saving()) {
    out_->doubles[prefix_ + key] = v;
    return;
  }
  v = doubles_of(key, size);
}

void StateArchive::item(const std::string& key, std::vector<uint64_t>& v, size_t size) {
  if (saving()) {
    out_->u64s[prefix_ + key] = v;
    return;
  }
  v = u64s_of(key, size);
}

void StateArchive::item(const std::string& key, std::vector<uint32_t>& v, size_t size) {
  if (saving()) {
    out_->u64s[prefix_ + key].assign(v.begin(), v.end());
    return;
  }
  const std::vector<uint64_t>& w = u64s_of(key, size);
  std::vector<uint32_t> out(w.size());
  for (size_t i = 0; i < w.size(); ++i) from_word(w[i], out[i]);
  v = std::move(out);
}

void StateArchive::item(const std::string& key, std::string& v) {
  const std::string k = prefix_ + key;
  if (saving()) {
    out_->strings[k] = v;
    return;
  }
  auto it = in_->strings.find(k);
  if (it == in_->strings.end()) reject("lacks the text entry '%s'", k.c_str());
  mark("strings", k);
  v = it->second;
}

void StateArchive::item(const std::string& key, Eigen::MatrixXf& m, Eigen::Index rows,
                        Eigen::Index cols) {
  if (saving()) {
    out_->floats[prefix_ + key].assign(m.data(), m.data() + m.size());
    return;
  }
  const std::vector<float>& f = floats_of(key, static_cast<size_t>(rows) * static_cast<size_t>(cols));
  m = Eigen::Map<const Eigen::MatrixXf>(f.data(), rows, cols);
}

void StateArchive::network(const std::string& key, nn::Mlp& net) {
  if (saving()) {
    out_->networks.push_back(net.to_data(prefix_ + key));
    return;
  }
  const NetworkData& nd = network_of(key);
  if (net.num_params() > 0) {
    const NetworkData expected = net.to_data(nd.name);
    if (!same_architecture(expected, nd))
      reject("network '%s' is %s, the learner's config builds %s", nd.name.c_str(),
             describe_architecture(nd).c_str(), describe_architecture(expected).c_str());
  }
  try {
    net = nn::Mlp::from_data(nd);
  } catch (const Error& e) {
    reject("network '%s': %s", nd.name.c_str(), e.what());
  }
}

void StateArchive::adam(const std::string& key, nn::Adam& adam) {
  uint64_t t = adam.t();
  item(key + "_t", t);
  this->adam(key, adam, t);
}

void StateArchive::adam(const std::string& key, nn::Adam& adam, uint64_t t) {
  Eigen::VectorXf m = adam.m(), v = adam.v();
  item(key + "_m", m, adam.size());
  item(key + "_v", v, adam.size());
  if (saving()) return;
  try {
    adam.restore(m, v, t);
  } catch (const Error& e) {
    reject("optimizer '%s%s': %s", prefix_.c_str(), key.c_str(), e.what());
  }
}

void StateArchive::rng(const std::string& key, Rng& rng) {
  const auto s = rng.state();
  std::vector<uint64_t> w(s.begin(), s.end());
  item(key, w, s.size());
  if (saving()) return;
  std::array<uint64_t, 6> r;
  std::copy(w.begin(), w.end(), r.begin());
  rng.set_state(r);
}

void StateArchive::normalizer(const std::string& key, RunningNormalizer& n, uint32_t dim) {
  std::vector<double> s;
  if (saving()) s = n.state();
  item(key, s);
  if (saving()) return;
  RunningNormalizer r;
  try {
    r.set_state(s);
  } catch (const Error& e) {
    reject("normalizer '%s%s': %s", prefix_.c_str(), key.c_str(), e.what());
  }
  if (r.dim() != dim)
    reject("normalizer '%s%s' has dimension %u, expected %u", prefix_.c_str(), key.c_str(),
           r.dim(), dim);
  n = std::move(r);
}

void StateArchive::datasets(std::vector<Dataset>& d) {
  if (saving()) {
    if (!nested_) out_->datasets = d;
    return;
  }
  d = in_->datasets;
  used_->insert("datasets");
}

bool StateArchive::has(const std::string& key) const {
  const std::string k = prefix_ + key;
  if (!loading()) fail(LFD_E_INTERNAL, "StateArchive::has('%s') while saving", k.c_str());
  if (in_->u64s.count(k) || in_->floats.count(k) || in_->doubles.count(k) ||
      in_->strings.count(k))
    return true;
  for (const NetworkData& nd : in_->networks)
    if (nd.name == k) return true;
  return false;
}

void StateArchive::finish() const {
  if (!loading()) return;
  auto check = [&](const char* kind, const std::string& key) {
    if (!used_->count(std::string(kind) + ":" + key))
      reject("holds the %s entry '%s', which this learner does not describe (a checkpoint of "
             "another configuration or version?)",
             kind, key.c_str());
  };
  for (const auto& kv : in_->u64s) check("u64s", kv.first);
  for (const auto& kv : in_->floats) check("floats", kv.first);
  for (const auto& kv : in_->doubles) check("doubles", kv.first);
  for (const auto& kv : in_->strings) check("strings", kv.first);
  for (const NetworkData& nd : in_->networks) check("networks", nd.name);
  if (!in_->datasets.empty() && !used_->count("datasets"))
    reject("holds demonstrations, which this learner does not describe");
}

}  // namespace lfd
