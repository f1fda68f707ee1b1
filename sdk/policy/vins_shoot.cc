#include "policy/vins_shoot.h"

#include <cmath>

#include "core/error.h"
#include "core/rng.h"
#include "data/hash64.h"
#include "policy/policy.h"

namespace lfd {
namespace {

double param(const std::map<std::string, double>& p, const std::string& key, double lo, double hi) {
  auto it = p.find(key);
  if (it == p.end())
    fail(LFD_E_FORMAT, "policy procedure '%s' lacks parameter '%s'", kVinsShootProcedure,
         key.c_str());
  const double v = it->second;
  if (!(v >= lo && v <= hi))
    fail(LFD_E_FORMAT, "policy procedure '%s' parameter '%s' is %g, expected [%g, %g]",
         kVinsShootProcedure, key.c_str(), v, lo, hi);
  return v;
}

uint32_t index_param(const std::map<std::string, double>& p, const std::string& key,
                     uint32_t bound) {
  const double v = param(p, key, 0, static_cast<double>(bound) - 1);
  if (v != std::floor(v))
    fail(LFD_E_FORMAT, "policy procedure '%s' parameter '%s' is %g, expected an integer",
         kVinsShootProcedure, key.c_str(), v);
  return static_cast<uint32_t>(v);
}

class VinsShoot : public ActProcedure {
 public:
  VinsShoot(const PolicySnapshot& snap, const Policy& policy)
      : params_(VinsShootParams::from_params(snap.procedure_params, snap.obs_dim)),
        value_(&policy.network("value")),
        model_(&policy.network("model")),
        as_(snap.act_space),
        obs_dim_(snap.obs_dim) {
    const uint32_t dm = static_cast<uint32_t>(params_.model_idx.size());
    const uint32_t dv = static_cast<uint32_t>(params_.value_pos.size());
    if (as_.is_discrete())
      fail(LFD_E_FORMAT, "policy procedure '%s' needs box actions, not %s", kVinsShootProcedure,
           as_.describe().c_str());
    if (model_->input_dim() != dm + as_.dim || model_->output_dim() != dm)
      fail(LFD_E_FORMAT, "policy network 'model' maps %u to %u values, expected %u to %u",
           model_->input_dim(), model_->output_dim(), dm + as_.dim, dm);
    if (value_->input_dim() != dv || value_->output_dim() != 1)
      fail(LFD_E_FORMAT, "policy network 'value' maps %u to %u values, expected %u to 1",
           value_->input_dim(), value_->output_dim(), dv);
  }
  void act(const Policy&, const float* obs, const float*, const float* base,
           float* act) const override {
    vins_shoot(params_, *value_, *model_, as_, obs, obs_dim_, base, act);
  }

 private:
  VinsShootParams params_;
  const nn::Mlp* value_;  // owned by the policy
  const nn::Mlp* model_;
  ActionSpace as_;
  uint32_t obs_dim_;
};

}  // namespace

void VinsShootParams::to_params(std::map<std::string, double>* out) const {
  auto& p = *out;
  p["k"] = k;
  p["alpha"] = alpha;
  p["option"] = zero_base ? 1 : 0;
  p["seed"] = static_cast<double>(seed);
  p["model_dims"] = static_cast<double>(model_idx.size());
  p["value_dims"] = static_cast<double>(value_pos.size());
  for (size_t j = 0; j < model_idx.size(); ++j) p["model." + std::to_string(j)] = model_idx[j];
  for (size_t j = 0; j < value_pos.size(); ++j) p["value." + std::to_string(j)] = value_pos[j];
}

VinsShootParams VinsShootParams::from_params(const std::map<std::string, double>& p,
                                             uint32_t obs_dim) {
  VinsShootParams s;
  s.k = static_cast<uint32_t>(param(p, "k", 1, 1 << 20));
  s.alpha = static_cast<float>(param(p, "alpha", 0, 1e6));
  s.zero_base = param(p, "option", 0, 1) != 0;
  s.seed = static_cast<uint64_t>(param(p, "seed", 0, 9007199254740992.0));
  const uint32_t dm = static_cast<uint32_t>(param(p, "model_dims", 1, obs_dim));
  const uint32_t dv = static_cast<uint32_t>(param(p, "value_dims", 1, dm));
  for (uint32_t j = 0; j < dm; ++j)
    s.model_idx.push_back(index_param(p, "model." + std::to_string(j), obs_dim));
  for (uint32_t j = 0; j < dv; ++j)
    s.value_pos.push_back(index_param(p, "value." + std::to_string(j), dm));
  return s;
}

Rng vins_obs_rng(uint64_t seed, const float* obs, uint32_t obs_dim) {
  Hash64 h(seed);
  h.update(obs, sizeof(float) * obs_dim);
  return Rng(h.digest());
}

void vins_candidate(const VinsShootParams& p, const ActionSpace& as, const float* base, Rng& rng,
                    float* out) {
  for (uint32_t d = 0; d < as.dim; ++d)
    out[d] = (p.zero_base ? 0.0f : base[d]) + p.alpha * static_cast<float>(rng.uniform(-1.0, 1.0));
  as.clip(out);
}

void vins_shoot(const VinsShootParams& p, const nn::Mlp& value, const nn::Mlp& model,
                const ActionSpace& as, const float* obs, uint32_t obs_dim, const float* base,
                float* act, Rng* rng) {
  thread_local nn::Matrix xm, ym, xv, yv;
  const Eigen::Index k = p.k, m = as.dim;
  const Eigen::Index dm = static_cast<Eigen::Index>(p.model_idx.size());
  const Eigen::Index dv = static_cast<Eigen::Index>(p.value_pos.size());
  Rng own = rng ? Rng(0) : vins_obs_rng(p.seed, obs, obs_dim);
  Rng& r = rng ? *rng : own;
  xm.resize(dm + m, k);
  for (Eigen::Index i = 0; i < k; ++i) {
    float* col = xm.col(i).data();
    for (Eigen::Index j = 0; j < dm; ++j) col[j] = obs[p.model_idx[j]];
    vins_candidate(p, as, base, r, col + dm);
  }
  model.infer_batch(xm, ym);  // predicted change of the model coordinates
  xv.resize(dv, k);
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = 0; j < dv; ++j) {
      const uint32_t q = p.value_pos[j];
      xv(j, i) = xm(q, i) + ym(q, i);
    }
  value.infer_batch(xv, yv);
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < k; ++i)
    if (yv(0, i) > yv(0, best)) best = i;
  for (Eigen::Index d = 0; d < m; ++d) act[d] = xm(dm + d, best);
}

std::unique_ptr<ActProcedure> make_vins_shoot(const PolicySnapshot& snap, const Policy& policy) {
  return std::unique_ptr<ActProcedure>(new VinsShoot(snap, policy));
}

}  // namespace lfd
