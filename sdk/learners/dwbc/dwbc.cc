#include "learners/dwbc/dwbc.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"

namespace lfd {
namespace {

const char* kOwner = "learner 'dwbc'";
constexpr uint64_t kNetSalt = 0x4457'4243'0001ull;
constexpr float kDMin = 0.1f, kDMax = 0.9f;

void gather(const nn::Matrix& src, const std::vector<uint32_t>& idx, nn::Matrix* dst) {
  gather_columns(src, idx.data(), idx.size(), *dst);
}

// The log-density input of the discriminator: detached, clipped to [-20,
// 10], rescaled to [0, 1].
nn::Matrix scaled_log_prob(const nn::Matrix& lp) {
  return ((lp.array().max(-20.0f).min(10.0f) + 20.0f) / 30.0f).matrix();
}

}  // namespace

DwbcLearner::DwbcLearner(const Config& cfg) {
  ConfigReader r(cfg, kOwner);
  hidden_.clear();
  for (int64_t h : r.get_int_list("hidden", {256, 256}, 1, 8192))
    hidden_.push_back(static_cast<uint32_t>(h));
  lr_ = static_cast<float>(r.get_double("lr", 1e-4, 1e-8, 1.0));
  policy_wd_ = static_cast<float>(r.get_double("policy_weight_decay", 5e-3, 0.0, 1.0));
  alpha_ = static_cast<float>(r.get_double("alpha", 7.5, 0.0, 1e6));
  eta_ = static_cast<float>(r.get_double("eta", 0.5, 1e-3, 1.0));
  batch_ = static_cast<uint32_t>(r.get_int("batch_size", 256, 1, 1 << 20));
  d_every_ = static_cast<uint32_t>(r.get_int("d_update_every", 100, 1, 1 << 20));
  pu_ = r.get_bool("pu", true);
  max_steps_ = static_cast<uint64_t>(r.get_int("steps", 500000, 1, int64_t{1} << 40));
  seed_ = static_cast<uint64_t>(r.get_int("seed", 0, 0, int64_t{1} << 52));
  curve_opt_ = read_curve_options(r);
  r.finish();
  resolved_ = r.resolved();
  curve_ = CurveRecorder(curve_opt_, {"policy_loss", "d_loss", "d_expert", "d_other"});
  rng_.seed_with(seed_);
}

void DwbcLearner::prepare() {
  if (prepared_) return;
  // D_E: the best level present; D_O: every other level (DWBC does not use their order).
  std::set<int32_t> present;
  for (const Dataset& ds : demos_)
    for (const Episode& ep : ds.episodes()) present.insert(ep.quality_level);
  d_ = make_offline_actor_data(demos_, {}, kOwner);  // statistics over D_E and D_O
  if (present.size() < 2)
    fail(LFD_E_STATE, "%s needs an expert level and at least one other (the demonstrations have "
         "%zu level%s)", kOwner, present.size(), present.size() == 1 ? "" : "s");
  const std::vector<int32_t> levels(present.begin(), present.end());
  obs_dim_ = d_.obs_dim;
  act_dim_ = d_.act_dim;
  expert_ = LevelSampler(d_.data.level, {levels[0]});
  other_ = LevelSampler(d_.data.level, std::vector<int32_t>(levels.begin() + 1, levels.end()));

  Rng init(seed_ ^ kNetSalt);
  rl::SquashedActorSpec as;
  as.obs_dim = obs_dim_;
  as.act_dim = act_dim_;
  as.hidden = hidden_;
  actor_ = rl::SquashedGaussianActor(as, init);
  nn::MlpSpec b1;
  b1.input_dim = obs_dim_ + act_dim_;
  b1.output_dim = 128;
  b1.output_activation = Activation::kRelu;
  branch_sa_ = nn::Mlp(b1, init);
  nn::MlpSpec b2 = b1;
  b2.input_dim = act_dim_;
  branch_lp_ = nn::Mlp(b2, init);
  nn::MlpSpec h;
  h.input_dim = 256;
  h.hidden = {256};
  h.activation = Activation::kRelu;
  h.output_dim = 1;
  head_ = nn::Mlp(h, init);
  nn::Adam::Options ao;
  ao.lr = lr_;
  ao.weight_decay = policy_wd_;
  actor_adam_ = nn::Adam(actor_.net().num_params(), ao);
  ao.weight_decay = 0;
  d_adam_ = nn::Adam(branch_sa_.num_params() + branch_lp_.num_params() + head_.num_params(), ao);
  prepared_ = true;
}

nn::RowVector DwbcLearner::discriminator(const nn::Matrix& s, const nn::Matrix& a,
                                         const nn::Matrix& logp_dim) {
  nn::Matrix sa(obs_dim_ + act_dim_, s.cols());
  sa.topRows(obs_dim_) = s;
  sa.bottomRows(act_dim_) = a;
  const nn::Matrix& h1 = branch_sa_.forward(sa);
  const nn::Matrix& h2 = branch_lp_.forward(scaled_log_prob(logp_dim));
  nn::Matrix h(256, s.cols());
  h.topRows(128) = h1;
  h.bottomRows(128) = h2;
  const nn::Matrix& out = head_.forward(h);
  raw_d_.resize(out.cols());
  nn::RowVector d(out.cols());
  for (Eigen::Index j = 0; j < out.cols(); ++j) {
    raw_d_[j] = 1.0f / (1.0f + std::exp(-out(0, j)));
    d[j] = std::min(kDMax, std::max(kDMin, raw_d_[j]));
  }
  return d;
}

void DwbcLearner::discriminator_backward(const nn::RowVector& dd) {
  nn::Matrix g(1, dd.size());
  for (Eigen::Index j = 0; j < dd.size(); ++j) {
    const float p = raw_d_[j];
    g(0, j) = (p < kDMin || p > kDMax) ? 0.0f : dd[j] * p * (1.0f - p);
  }
  nn::Matrix gh;
  head_.backward(g, &gh);
  branch_sa_.backward(gh.topRows(128));
  branch_lp_.backward(gh.bottomRows(128));
}

void DwbcLearner::step() {
  std::vector<uint32_t> ie, io, re, ro;
  expert_.sample_pooled(batch_, rng_, &ie, &re);
  other_.sample_pooled(batch_, rng_, &io, &ro);
  nn::Matrix se, ae, so, ao;
  gather(d_.data.obs, ie, &se);
  gather(d_.data.act, ie, &ae);
  gather(d_.data.obs, io, &so);
  gather(d_.data.act, io, &ao);
  const float n = static_cast<float>(batch_);

  // Log-densities per dimension (the discriminator's input, detached).
  nn::Matrix lpe_dim, lpo_dim;
  actor_.log_prob(se, ae, &lpe_dim);
  actor_.log_prob(so, ao, &lpo_dim);

  // Discriminator step every d_every steps, on the same batch:
  //   PU: mean[-log dE - log(1 - dO) / eta + log(1 - dE)]; plain BCE with pu=false.
  if (steps_ % d_every_ == 0) {
    branch_sa_.zero_grad();
    branch_lp_.zero_grad();
    head_.zero_grad();
    const nn::RowVector de = discriminator(se, ae, lpe_dim);
    nn::RowVector gde(de.size());
    double loss = 0;
    for (Eigen::Index j = 0; j < de.size(); ++j) {
      if (pu_) {
        loss += (-std::log(de[j]) + std::log(1.0f - de[j])) / n;
        gde[j] = (-1.0f / de[j] - 1.0f / (1.0f - de[j])) / n;
      } else {
        loss += -std::log(de[j]) / n;
        gde[j] = -1.0f / de[j] / n;
      }
    }
    discriminator_backward(gde);
    const nn::RowVector dO = discriminator(so, ao, lpo_dim);
    nn::RowVector gdo(dO.size());
    const float inv_eta = pu_ ? 1.0f / eta_ : 1.0f;
    for (Eigen::Index j = 0; j < dO.size(); ++j) {
      loss += -std::log(1.0f - dO[j]) * inv_eta / n;
      gdo[j] = inv_eta / (1.0f - dO[j]) / n;
    }
    discriminator_backward(gdo);
    nn::Vector params(d_adam_.size()), grads(d_adam_.size());
    const Eigen::Index n1 = static_cast<Eigen::Index>(branch_sa_.num_params()),
                       n2 = static_cast<Eigen::Index>(branch_lp_.num_params());
    params << branch_sa_.params(), branch_lp_.params(), head_.params();
    grads << branch_sa_.grads(), branch_lp_.grads(), head_.grads();
    d_adam_.step(params, grads);
    branch_sa_.params() = params.head(n1);
    branch_lp_.params() = params.segment(n1, n2);
    head_.params() = params.tail(static_cast<Eigen::Index>(head_.num_params()));
    last_d_loss_ = loss;
  }

  // Policy step (d held fixed):
  //   alpha E_E[-log pi] - E_E[-log pi (eta / (dE (1 - dE)) + 1)] + E_O[-log pi (1 / (1 - dO) - 1)],
  // with dO < 0.5 counted as 0 (the authors' code).
  const nn::RowVector de = discriminator(se, ae, lpe_dim);
  const nn::RowVector dO = discriminator(so, ao, lpo_dim);
  nn::RowVector we(de.size()), wo(dO.size());
  for (Eigen::Index j = 0; j < de.size(); ++j)
    we[j] = alpha_ - (eta_ / (de[j] * (1.0f - de[j])) + 1.0f);
  for (Eigen::Index j = 0; j < dO.size(); ++j) {
    const float d = dO[j] < 0.5f ? 0.0f : dO[j];
    wo[j] = 1.0f / (1.0f - d) - 1.0f;
  }
  actor_.net().zero_grad();
  double loss = 0;
  const nn::RowVector lpe = actor_.log_prob(se, ae);
  loss += -(we.array() * lpe.array()).sum() / n;
  actor_.log_prob_backward((-we / n).eval());
  const nn::RowVector lpo = actor_.log_prob(so, ao);
  loss += -(wo.array() * lpo.array()).sum() / n;
  actor_.log_prob_backward((-wo / n).eval());
  if (!std::isfinite(loss))
    fail(LFD_E_NUMERIC, "%s: policy loss became %g at step %llu; try a lower 'lr'", kOwner, loss,
         static_cast<unsigned long long>(steps_));
  actor_adam_.step(actor_.net().params(), actor_.net().grads());
  last_policy_loss_ = loss;
  ++steps_;
}

void DwbcLearner::mean_discriminator(double* expert, double* other) {
  prepare();
  auto mean_of = [&](const LevelSampler& s) {
    std::vector<uint32_t> idx = s.members(0);
    for (size_t k = 1; k < s.num_levels(); ++k)
      idx.insert(idx.end(), s.members(k).begin(), s.members(k).end());
    nn::Matrix x, a, lp;
    gather(d_.data.obs, idx, &x);
    gather(d_.data.act, idx, &a);
    actor_.log_prob(x, a, &lp);
    return static_cast<double>(discriminator(x, a, lp).mean());
  };
  *expert = mean_of(expert_);
  *other = mean_of(other_);
}

TrainReport DwbcLearner::iterate(uint64_t budget_left, ProgressReporter& progress) {
  prepare();
  started_ = true;
  progress.set_names("policy loss", "discriminator loss");
  {
    const CurveClock clock(curve_);  // paused at the end of the block, also by a throw
    uint64_t n = std::min<uint64_t>(1000, max_steps_ - steps_);
    if (budget_left > 0) n = std::min(n, budget_left);
    for (uint64_t i = 0; i < n; ++i) {
      step();
      progress.report(steps_, last_policy_loss_, last_d_loss_);
    }
    if (curve_.enabled()) {
      CurveRow row;
      row.steps = steps_;
      double de = NAN, dO = NAN;
      mean_discriminator(&de, &dO);
      row.values = {last_policy_loss_, last_d_loss_, de, dO};
      curve_.record(env_, row, [this] { return export_policy(); });
    }
  }
  ++iteration_;
  TrainReport report;
  report.finished = finished();
  report.iteration = iteration_;
  report.steps = steps_;
  report.loss = last_policy_loss_;
  report.validation_loss = last_d_loss_;
  report.elapsed_seconds = progress.elapsed();
  return report;
}

PolicySnapshot DwbcLearner::export_policy() const {
  if (!prepared_ || steps_ == 0)
    fail(LFD_E_STATE, "%s has not been trained yet; call lfd_learner_train first", kOwner);
  return offline_actor_snapshot("dwbc", d_, actor_, resolved_, demos_, steps_);
}

void DwbcLearner::describe_state(StateArchive& ar) {
  ar.datasets(demos_);
  ar.item("prepared", prepared_);
  if (!prepared_) return;
  if (ar.loading()) {
    prepared_ = false;
    prepare();
    started_ = true;
  }
  ar.item("steps", steps_);
  ar.item("iteration", iteration_);
  ar.rng("rng", rng_);
  ar.network("actor", actor_.net());
  ar.network("d_sa", branch_sa_);
  ar.network("d_logp", branch_lp_);
  ar.network("d_head", head_);
  ar.adam("actor_adam", actor_adam_);
  ar.adam("d_adam", d_adam_);
  ar.item("policy_loss", last_policy_loss_);
  ar.item("d_loss", last_d_loss_);
  if (curve_.enabled()) ar.nested("curve.", [&](StateArchive& a) { curve_.describe(a); });
}

}  // namespace lfd
