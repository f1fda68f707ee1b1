#include "rl/actor_critic.h"

#include <cmath>

#include "core/error.h"
#include "nn/categorical.h"
#include "nn/gaussian.h"

namespace lfd::rl {

namespace {

uint32_t pi_outputs(const ActionSpace& as) { return as.is_discrete() ? as.n : as.dim; }

void check_space(uint32_t obs_dim, const ActionSpace& as) {
  if (obs_dim == 0) fail(LFD_E_INVALID_ARGUMENT, "actor-critic: obs_dim must be > 0");
  if (as.is_discrete() ? as.n < 2 : as.dim == 0)
    fail(LFD_E_INVALID_ARGUMENT, "actor-critic: action space %s has no choice to make",
         as.describe().c_str());
}

}  // namespace

ActorCritic::ActorCritic(const ActorCriticSpec& spec, Rng& rng)
    : obs_dim_(spec.obs_dim), act_space_(spec.act_space) {
  check_space(obs_dim_, act_space_);
  nn::MlpSpec ps;
  ps.input_dim = obs_dim_;
  ps.hidden = spec.hidden;
  ps.activation = spec.activation;
  ps.output_dim = pi_outputs(act_space_);
  ps.output_init_scale = spec.ortho_init ? 0.01f : 1.0f;
  ps.init = spec.ortho_init ? nn::MlpInit::kOrthogonal : nn::MlpInit::kFanInUniform;
  pi_ = nn::Mlp(ps, rng);
  nn::MlpSpec vs = ps;
  vs.output_dim = 1;
  vs.output_init_scale = 1.0f;
  vf_ = nn::Mlp(vs, rng);
  if (!discrete()) log_std_ = nn::Vector::Constant(act_space_.dim, spec.log_std_init);
}

ActorCritic::ActorCritic(uint32_t obs_dim, const ActionSpace& act_space, const NetworkData& pi,
                         const NetworkData& vf, const std::vector<float>& log_std)
    : obs_dim_(obs_dim), act_space_(act_space) {
  check_space(obs_dim_, act_space_);
  pi_ = nn::Mlp::from_data(pi);
  vf_ = nn::Mlp::from_data(vf);
  if (pi_.input_dim() != obs_dim_ || vf_.input_dim() != obs_dim_ ||
      pi_.output_dim() != pi_outputs(act_space_) || vf_.output_dim() != 1)
    fail(LFD_E_FORMAT, "actor-critic networks (%u -> %u, %u -> %u) do not fit %u observation "
         "values and %s actions", pi_.input_dim(), pi_.output_dim(), vf_.input_dim(),
         vf_.output_dim(), obs_dim_, act_space_.describe().c_str());
  const size_t want = discrete() ? 0 : act_space_.dim;
  if (log_std.size() != want)
    fail(LFD_E_FORMAT, "actor-critic log_std has %zu values, expected %zu", log_std.size(), want);
  for (float v : log_std)
    if (!std::isfinite(v)) fail(LFD_E_FORMAT, "actor-critic log_std is not finite");
  log_std_ = Eigen::Map<const nn::Vector>(log_std.data(), static_cast<Eigen::Index>(want));
}

void ActorCritic::sample(const nn::Matrix& x, Rng& rng, nn::Matrix* actions,
                         nn::RowVector* log_prob, nn::RowVector* value) const {
  nn::Matrix out;
  pi_.infer_batch(x, out);
  if (discrete()) {
    std::vector<int32_t> a;
    nn::categorical_sample(out, rng, &a);
    *log_prob = nn::categorical_log_prob(out, a);
    actions->resize(1, out.cols());
    for (Eigen::Index c = 0; c < out.cols(); ++c) (*actions)(0, c) = static_cast<float>(a[c]);
  } else {
    nn::GaussianParams p;
    nn::gaussian_params(gaussian_spec(), out, &log_std_, &p);
    nn::gaussian_sample(p, false, rng, actions);
    *log_prob = nn::gaussian_log_prob(p, *actions, false);
  }
  this->value(x, value);
}

nn::GaussianSpec ActorCritic::gaussian_spec() const {
  nn::GaussianSpec gs;
  gs.act_dim = act_space_.dim;
  gs.log_std_min = kLogStdMin;
  gs.log_std_max = kLogStdMax;
  return gs;
}

void ActorCritic::value(const nn::Matrix& x, nn::RowVector* value) const {
  nn::Matrix v;
  vf_.infer_batch(x, v);
  *value = v.row(0);
}

size_t ActorCritic::num_params() const {
  return pi_.num_params() + static_cast<size_t>(log_std_.size()) + vf_.num_params();
}

void ActorCritic::get_params(nn::Vector* p) const {
  const Eigen::Index a = static_cast<Eigen::Index>(pi_.num_params()), l = log_std_.size(),
                     v = static_cast<Eigen::Index>(vf_.num_params());
  p->resize(a + l + v);
  p->segment(0, a) = pi_.params();
  p->segment(a, l) = log_std_;
  p->segment(a + l, v) = vf_.params();
}

void ActorCritic::set_params(const nn::Vector& p) {
  const Eigen::Index a = static_cast<Eigen::Index>(pi_.num_params()), l = log_std_.size(),
                     v = static_cast<Eigen::Index>(vf_.num_params());
  if (p.size() != a + l + v)
    fail(LFD_E_DIMENSION, "actor-critic: %lld parameters given, %lld expected",
         static_cast<long long>(p.size()), static_cast<long long>(a + l + v));
  pi_.params() = p.segment(0, a);
  log_std_ = p.segment(a, l);
  vf_.params() = p.segment(a + l, v);
}

void ActorCritic::get_grads(const nn::Vector& log_std_grad, nn::Vector* g) const {
  const Eigen::Index a = static_cast<Eigen::Index>(pi_.num_params()), l = log_std_.size(),
                     v = static_cast<Eigen::Index>(vf_.num_params());
  g->resize(a + l + v);
  g->segment(0, a) = pi_.grads();
  if (l) g->segment(a, l) = log_std_grad;
  g->segment(a + l, v) = vf_.grads();
}

PolicySnapshot ActorCritic::snapshot(const std::string& algorithm,
                                     const RunningNormalizer* norm) const {
  PolicySnapshot s;
  s.algorithm = algorithm;
  s.obs_dim = obs_dim_;
  s.act_space = act_space_;
  if (norm) {
    s.obs_shift = norm->shift();
    s.obs_scale = norm->scale();
    s.obs_clip = static_cast<float>(norm->clip());
  }
  s.networks.push_back(pi_.to_data("pi"));
  s.networks.push_back(vf_.to_data("vf"));
  s.squash = Squash::kNone;
  if (discrete()) {
    s.head = HeadKind::kCategorical;
    s.act_kind = LFD_ACT_ARGMAX;
  } else {
    s.head = HeadKind::kGaussian;
    s.log_std.assign(log_std_.data(), log_std_.data() + log_std_.size());
    s.act_kind = LFD_ACT_MEAN;
  }
  return s;
}

}  // namespace lfd::rl
