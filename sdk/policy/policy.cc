#include "policy/policy.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/error.h"
#include "policy/act_procedures.h"

namespace lfd {
namespace {

// Per-thread scratch shared by all policies: grows, never shrinks. An Eigen
// vector, so it is 64-byte aligned like every other nn buffer (results of the
// vectorized kernels must not depend on where the scratch happens to be).
float* thread_scratch(size_t n) {
  thread_local nn::Vector buf;
  if (static_cast<size_t>(buf.size()) < n) buf.resize(static_cast<Eigen::Index>(n));
  return buf.data();
}

}  // namespace

Policy::Policy(PolicySnapshot snapshot) : snap_(std::move(snapshot)) {
  snap_.validate();
  nets_.reserve(snap_.networks.size());
  size_t widest = 0;
  for (const auto& nd : snap_.networks) {
    names_.push_back(nd.name);
    nets_.push_back(nn::Mlp::from_data(nd));
    widest = std::max(widest, nets_.back().scratch_size());
  }
  for (size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == "pi") pi_ = &nets_[i];
  if (!pi_) fail(LFD_E_FORMAT, "policy has no network named 'pi'");
  // scratch: normalized obs | pi output | base action | network scratch
  scratch_floats_ = snap_.obs_dim + pi_->output_dim() + act_dim() + widest;
  if (snap_.act_kind == LFD_ACT_PROCEDURE) {
    const ActProcedureEntry* entry = find_act_procedure(snap_.procedure);
    if (!entry) {
      std::string known;
      for (const std::string& n : act_procedure_names()) known += (known.empty() ? "" : ", ") + n;
      fail(LFD_E_FORMAT, "policy uses action procedure '%s', which this build does not have "
           "(it has: %s)", snap_.procedure.c_str(), known.c_str());
    }
    procedure_ = entry->make(snap_, *this);
  }
}

Policy::~Policy() = default;

const nn::Mlp& Policy::network(const std::string& name) const {
  for (size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return nets_[i];
  fail(LFD_E_NOT_FOUND, "policy has no network named '%s'", name.c_str());
}

void Policy::normalize(const float* obs, float* out) const {
  const uint32_t d = snap_.obs_dim;
  if (snap_.obs_shift.empty()) {
    std::copy(obs, obs + d, out);
    return;
  }
  const float c = snap_.obs_clip;
  for (uint32_t i = 0; i < d; ++i) {
    const float v = (obs[i] - snap_.obs_shift[i]) * snap_.obs_scale[i];
    out[i] = v < -c ? -c : (v > c ? c : v);
  }
}

void Policy::output_to_action(const float* out, float* act) const {
  const ActionSpace& as = snap_.act_space;
  if (snap_.head == HeadKind::kCategorical) {
    uint32_t best = 0;
    for (uint32_t i = 1; i < as.n; ++i)
      if (out[i] > out[best]) best = i;
    act[0] = static_cast<float>(best);
    return;
  }
  // Deterministic and Gaussian heads: the mean is the first act_dim outputs.
  for (uint32_t i = 0; i < as.dim; ++i) {
    float m = out[i];
    if (snap_.squash == Squash::kTanh)
      m = as.low[i] + 0.5f * (std::tanh(m) + 1.0f) * (as.high[i] - as.low[i]);
    act[i] = m;
  }
  as.clip(act);
}

void Policy::act(const float* obs, float* act) const {
  require_finite(obs, snap_.obs_dim, "obs");
  float* s = thread_scratch(scratch_floats_);
  float* xn = s;
  float* out = xn + snap_.obs_dim;
  float* base = out + pi_->output_dim();
  float* net_scratch = base + act_dim();
  normalize(obs, xn);
  pi_->infer(xn, out, net_scratch);
  if (procedure_) {
    output_to_action(out, base);
    procedure_->act(*this, obs, xn, base, act);
    snap_.act_space.clip(act);  // whatever the procedure chose stays inside the bounds
  } else {
    output_to_action(out, act);
  }
}

void Policy::act_batch(uint32_t n, const float* obs, float* act) const {
  const uint32_t d = snap_.obs_dim, a = act_dim();
  require_finite(obs, static_cast<size_t>(n) * d, "obs");
  if (procedure_ || n < 8) {
    for (uint32_t i = 0; i < n; ++i) this->act(obs + static_cast<size_t>(i) * d, act + static_cast<size_t>(i) * a);
    return;
  }
  thread_local nn::Matrix x, y;
  x.resize(d, n);
  for (uint32_t i = 0; i < n; ++i) normalize(obs + static_cast<size_t>(i) * d, x.col(i).data());
  pi_->infer_batch(x, y);
  for (uint32_t i = 0; i < n; ++i) output_to_action(y.col(i).data(), act + static_cast<size_t>(i) * a);
}

}  // namespace lfd
