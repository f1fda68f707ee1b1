#include "learners/sprinql/sprinql.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"

namespace lfd {
namespace {

constexpr uint64_t kNetSalt = 0x5350'524E'514C'0001ull;

const char* name_of(SoftQLearner::Variant v) {
  switch (v) {
    case SoftQLearner::Variant::kSprinql: return "sprinql";
    case SoftQLearner::Variant::kIqLearn: return "iqlearn";
    case SoftQLearner::Variant::kSqil: return "sqil";
  }
  return "?";
}

std::vector<int32_t> to_levels(const std::vector<int64_t>& v) {
  std::vector<int32_t> out;
  for (int64_t x : v) out.push_back(static_cast<int32_t>(x));
  return out;
}

std::string join(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ",") + strformat("%.6g", x);
  return s;
}

// The columns of `idx` of a matrix.
void gather(const nn::Matrix& src, const std::vector<uint32_t>& idx, nn::Matrix* dst) {
  gather_columns(src, idx.data(), idx.size(), *dst);
}

// x repeated `times` times side by side (times * B columns).
nn::Matrix tile(const nn::Matrix& x, uint32_t times) {
  nn::Matrix out(x.rows(), x.cols() * times);
  for (uint32_t k = 0; k < times; ++k) out.middleCols(k * x.cols(), x.cols()) = x;
  return out;
}

}  // namespace

SoftQLearner::SoftQLearner(const Config& cfg, Variant variant) : variant_(variant) {
  const std::string owner = std::string("learner '") + name_of(variant) + "'";
  ConfigReader r(cfg, owner);
  const bool sprinql = variant == Variant::kSprinql, iq = variant == Variant::kIqLearn,
             sqil = variant == Variant::kSqil;
  levels_cfg_ = to_levels(r.get_int_list("levels", {}, -1, 1000));
  if (sqil) demo_levels_cfg_ = to_levels(r.get_int_list("demo_levels", {0}, -1, 1000));
  hidden_.clear();
  for (int64_t h : r.get_int_list("hidden", {256, 256}, 1, 8192))
    hidden_.push_back(static_cast<uint32_t>(h));
  activation_ = r.get_choice("activation", "relu", {"relu", "tanh"}) == "relu" ? Activation::kRelu
                                                                              : Activation::kTanh;
  // IQ-Learn's MuJoCo scripts: actor 3e-5, critic 3e-4, no weight decay, one
  // Q; SPRINQL's code: 3e-4 / 3e-4, weight decay 1e-3, two Qs.
  actor_lr_ = static_cast<float>(r.get_double("actor_lr", iq ? 3e-5 : 3e-4, 1e-8, 1.0));
  critic_lr_ = static_cast<float>(r.get_double("critic_lr", 3e-4, 1e-8, 1.0));
  weight_decay_ = static_cast<float>(r.get_double("weight_decay", sprinql ? 1e-3 : 0.0, 0.0, 1.0));
  gamma_ = static_cast<float>(r.get_double("gamma", 0.99, 0.0, 0.9999));
  tau_ = static_cast<float>(r.get_double("tau", 0.005, 0.0, 1.0));
  alpha_init_ = static_cast<float>(r.get_double("temperature", 0.01, 1e-6, 100.0));
  learn_alpha_ = r.get_bool("learn_temperature", false);
  alpha_lr_ = static_cast<float>(r.get_double("temperature_lr", 3e-4, 1e-8, 1.0));
  heads_ = static_cast<uint32_t>(r.get_int("q_heads", iq ? 1 : 2, 1, 16));
  batch_ = static_cast<uint32_t>(r.get_int("batch_size", 256, 1, 1 << 20));
  max_steps_ = static_cast<uint64_t>(
      r.get_int("steps", sprinql ? 1000000 : 500000, 1, int64_t{1} << 40));
  seed_ = static_cast<uint64_t>(r.get_int("seed", 0, 0, int64_t{1} << 52));
  if (!sqil) chi2_alpha_ = static_cast<float>(r.get_double("chi2_alpha", 0.5, 1e-6, 1e6));
  if (sprinql) {
    rr_coef_ = static_cast<float>(r.get_double("rr_coef", 1.0, 0.0, 1e6));
    rr_relu_ = r.get_bool("rr_relu", false);
    cql_coef_ = static_cast<float>(r.get_double("cql_coef", 1.0, 0.0, 1e6));
    cql_samples_ = static_cast<uint32_t>(r.get_int("cql_samples", 25, 1, 4096));
    q_clip_ = static_cast<float>(r.get_double("q_clip", 100.0, 1e-3, 1e9));
    weights_mode_ = r.get_choice("weights", "batch_mean", {"batch_mean", "normalized", "uniform"});
    pooled_ = r.get_choice("sampling", "per_level", {"per_level", "pooled"}) == "pooled";
    ema_kl_ = r.get_bool("ema_kl", false);
    ema_kl_start_ = static_cast<uint64_t>(r.get_int("ema_kl_start", 500000, 0, int64_t{1} << 40));
    ema_kl_coef_ = static_cast<float>(r.get_double("ema_kl_coef", 1e-3, 0.0, 1e6));
    ema_tau_ = static_cast<float>(r.get_double("ema_tau", 3e-5, 0.0, 1.0));
    reward_opt_ = read_reference_reward_options(r);
  } else {
    rr_coef_ = 0;
    cql_coef_ = 0;
    weights_mode_ = "uniform";
    pooled_ = iq;  // IQ-both pools the levels; SQIL balances demonstrations and the rest
    if (sqil) lambda_samp_ = static_cast<float>(r.get_double("lambda_samp", 1.0, 0.0, 1e6));
  }
  curve_opt_ = read_curve_options(r);
  r.finish();
  resolved_ = r.resolved();
  curve_columns_ = {"critic_loss", "dm", "rr", "cql", "v0", "actor_loss", "temperature"};
  curve_ = CurveRecorder(curve_opt_, curve_columns_);
  rng_.seed_with(seed_);
}

std::string SoftQLearner::algorithm() const { return name_of(variant_); }

bool SoftQLearner::finished() const {
  if (!prepared_) return false;
  if (uses_reward() && !reward_ready_) return false;
  return steps_ >= max_steps_;
}

float SoftQLearner::temperature() const {
  return learn_alpha_ ? std::exp(log_alpha_[0]) : alpha_init_;
}

void SoftQLearner::prepare() {
  if (prepared_) return;
  const std::string owner = "learner '" + algorithm() + "'";
  // Which levels: the configured ones, else every level present (ascending: best first).
  levels_ = levels_cfg_;
  if (levels_.empty()) {
    std::set<int32_t> present;
    for (const Dataset& ds : demos_)
      for (const Episode& ep : ds.episodes()) present.insert(ep.quality_level);
    levels_.assign(present.begin(), present.end());
  }
  // Observation statistics pooled over every used level.
  d_ = make_offline_actor_data(demos_, levels_, owner);
  obs_dim_ = d_.obs_dim;
  act_dim_ = d_.act_dim;
  const Transitions& data = d_.data;
  if (variant_ == Variant::kSqil) {
    sampler_ = LevelSampler(data.level, demo_levels_cfg_);
    std::vector<int32_t> others;
    for (int32_t l : levels_)
      if (std::find(demo_levels_cfg_.begin(), demo_levels_cfg_.end(), l) == demo_levels_cfg_.end())
        others.push_back(l);
    has_others_ = !others.empty();
    if (has_others_) others_ = LevelSampler(data.level, others);
  } else {
    sampler_ = LevelSampler(data.level, levels_);
  }

  Rng init(seed_ ^ kNetSalt);
  if (uses_reward())
    reward_ = ReferenceReward(reward_opt_, RankedTransitions{&d_.data, &sampler_}, init);
  rl::SquashedActorSpec as;
  as.obs_dim = obs_dim_;
  as.act_dim = act_dim_;
  as.hidden = hidden_;
  as.activation = activation_;
  actor_ = rl::SquashedGaussianActor(as, init);
  ema_actor_ = actor_.net();
  rl::QEnsembleSpec qs;
  qs.obs_dim = obs_dim_;
  qs.act_dim = act_dim_;
  qs.heads = heads_;
  qs.hidden = hidden_;
  qs.activation = activation_;
  q_ = rl::QEnsemble(qs, init);
  nn::Adam::Options ao;
  ao.weight_decay = weight_decay_;
  ao.lr = actor_lr_;
  actor_adam_ = nn::Adam(actor_.net().num_params(), ao);
  ao.lr = critic_lr_;
  q_adam_.clear();
  for (size_t k = 0; k < q_.size(); ++k) q_adam_.emplace_back(q_.head(k).num_params(), ao);
  log_alpha_ = nn::Vector::Constant(1, std::log(alpha_init_));
  nn::Adam::Options aa;
  aa.lr = alpha_lr_;
  alpha_adam_ = nn::Adam(1, aa);
  reward_ready_ = !uses_reward() || reward_opt_.steps == 0;
  if (uses_reward() && reward_ready_) finish_reward();
  prepared_ = true;
}

void SoftQLearner::finish_reward() {
  reward_means_ = reward_.level_means();
  rbar_ = reward_.reward_of_data();
  reward_ready_ = true;
}

std::vector<double> SoftQLearner::level_weights() const {
  if (weights_mode_ == "uniform" || reward_means_.empty())
    return std::vector<double>(std::max<size_t>(1, levels_.size()), 1.0);
  if (weights_mode_ == "normalized") return ReferenceReward::normalized(reward_means_);
  return reward_means_;  // batch_mean: each batch's level mean, about these
}

void SoftQLearner::sample_batch(Rng& rng, Batch* b) {
  std::vector<uint32_t> idx, rank;
  if (variant_ == Variant::kSqil) {
    sampler_.sample_pooled(batch_, rng, &idx, &rank);
    b->demo = static_cast<Eigen::Index>(idx.size());
    if (has_others_) {
      std::vector<uint32_t> oi, orank;
      others_.sample_pooled(batch_, rng, &oi, &orank);
      idx.insert(idx.end(), oi.begin(), oi.end());
      for (uint32_t r : orank) rank.push_back(r + static_cast<uint32_t>(sampler_.num_levels()));
    } else {
      // SQIL-E: the zero-reward half is the policy's own actions at
      // demonstration states (their successors taken from the data).
      std::vector<uint32_t> di, drank;
      sampler_.sample_pooled(batch_, rng, &di, &drank);
      idx.insert(idx.end(), di.begin(), di.end());
      rank.insert(rank.end(), drank.begin(), drank.end());
    }
  } else if (pooled_) {
    sampler_.sample_pooled(static_cast<size_t>(batch_) * (variant_ == Variant::kSprinql ? levels_.size() : 1),
                           rng, &idx, &rank);
  } else {
    sampler_.sample_balanced(batch_, rng, &idx, &rank);
  }
  const Transitions& data = d_.data;
  gather(data.obs, idx, &b->s);
  gather(data.act, idx, &b->a);
  gather(data.next_obs, idx, &b->s2);
  const Eigen::Index n = static_cast<Eigen::Index>(idx.size());
  b->notdone.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) b->notdone[j] = data.terminal[idx[j]] ? 0.0f : 1.0f;
  b->rank = rank;
  if (variant_ == Variant::kSqil) {
    b->reward = nn::RowVector::Zero(n);
    b->reward.head(b->demo).setOnes();
    if (!has_others_) {
      nn::Matrix ap;
      nn::RowVector lp;
      actor_.sample(b->s.rightCols(n - b->demo), rng, &ap, &lp);
      b->a.rightCols(n - b->demo) = ap;
    }
    return;
  }
  b->rbar.resize(n);
  b->w.resize(n);
  if (uses_reward()) {
    for (Eigen::Index j = 0; j < n; ++j) b->rbar[j] = rbar_[idx[j]];
    std::vector<double> sum(levels_.size(), 0.0), count(levels_.size(), 0.0);
    for (Eigen::Index j = 0; j < n; ++j) {
      sum[rank[j]] += b->rbar[j];
      count[rank[j]] += 1;
    }
    const std::vector<double> fixed = level_weights();
    for (Eigen::Index j = 0; j < n; ++j) {
      const uint32_t k = rank[j];
      b->w[j] = static_cast<float>(weights_mode_ == "batch_mean" ? sum[k] / count[k] : fixed[k]);
    }
  } else {
    b->rbar.setZero();
    b->w.setOnes();
  }
}

double SoftQLearner::critic_step(const Batch& b, Rng& rng, bool apply) {
  const Eigen::Index n = b.s.cols();
  const float alpha = temperature();
  const size_t heads = q_.size();
  const float inv_k = 1.0f / static_cast<float>(heads);
  // Soft value of the successors from the target critics and the current actor.
  nn::Matrix a2, x2;
  nn::RowVector lp2, qt2;
  actor_.sample(b.s2, rng, &a2, &lp2);
  rl::stack_rows(b.s2, a2, &x2);
  q_.target_min(x2, &qt2);
  nn::RowVector y(n);
  const bool sqil = variant_ == Variant::kSqil;
  for (Eigen::Index j = 0; j < n; ++j) {
    const float v = qt2[j] - alpha * lp2[j];
    y[j] = sqil ? b.reward[j] + gamma_ * b.notdone[j] * v
                : gamma_ * b.notdone[j] * std::max(-q_clip_, std::min(q_clip_, v));
  }

  // Inputs per head: [data (n) | V actions (n) | CQL uniform (n Nu) | CQL policy (n Np)].
  const bool cql = cql_coef_ > 0.0f, with_v = !sqil;
  const uint32_t nu = cql ? cql_samples_ : 0, np = cql ? cql_samples_ : 0;
  nn::Matrix acts(act_dim_, n * (1 + (with_v ? 1 : 0) + nu + np));
  acts.leftCols(n) = b.a;
  nn::RowVector lpv, lpp;
  Eigen::Index col = n;
  if (with_v) {
    nn::Matrix av;
    actor_.sample(b.s, rng, &av, &lpv);
    acts.middleCols(col, n) = av;
    col += n;
  }
  if (cql) {
    for (Eigen::Index j = 0; j < n * nu; ++j)
      for (uint32_t i = 0; i < act_dim_; ++i)
        acts(i, col + j) = static_cast<float>(rng.uniform(-1.0, 1.0));
    col += n * nu;
    nn::Matrix ap;
    actor_.sample(tile(b.s, np), rng, &ap, &lpp);
    acts.middleCols(col, n * np) = ap;
  }
  nn::Matrix x;
  rl::stack_rows(tile(b.s, static_cast<uint32_t>(acts.cols() / n)), acts, &x);
  std::vector<nn::RowVector> out(heads);
  for (size_t k = 0; k < heads; ++k) out[k] = q_.head(k).forward(x).row(0);

  std::vector<nn::RowVector> dout(heads);
  for (size_t k = 0; k < heads; ++k) dout[k] = nn::RowVector::Zero(x.cols());
  // v0 = (1 - gamma) mean V(s), V = min_k Q_k(s, a~pi) - alpha log pi.
  double v0 = 0;
  if (with_v) {
    for (Eigen::Index j = 0; j < n; ++j) {
      size_t best = 0;
      for (size_t k = 1; k < heads; ++k)
        if (out[k][n + j] < out[best][n + j]) best = k;
      v0 += out[best][n + j] - alpha * lpv[j];
      dout[best][n + j] += (1.0f - gamma_) / static_cast<float>(n);
    }
    v0 *= (1.0 - gamma_) / static_cast<double>(n);
  }
  double dm = 0, rr = 0, cqlv = 0, sq = 0;
  const float chi = 1.0f / (4.0f * chi2_alpha_);
  for (size_t k = 0; k < heads; ++k) {
    nn::RowVector& g = dout[k];
    if (sqil) {
      const Eigen::Index nd = b.demo, ns = n - nd;
      for (Eigen::Index j = 0; j < n; ++j) {
        const float d = out[k][j] - y[j];
        const bool demo = j < nd;
        const float scale = demo ? 1.0f / static_cast<float>(nd) : lambda_samp_ / static_cast<float>(ns);
        sq += inv_k * scale * d * d;
        g[j] += inv_k * scale * 2.0f * d;
      }
      continue;
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      const float pred = out[k][j] - y[j];  // the implied reward T^pi Q
      dm += inv_k * (-b.w[j] * pred + chi * pred * pred) / static_cast<double>(n);
      float gj = (-b.w[j] + 2.0f * chi * pred) / static_cast<float>(n);
      if (rr_coef_ > 0.0f) {
        const float q = out[k][j], r = b.rbar[j];
        if (rr_relu_) {
          // (Q - r)^2 + y^2 + 2 ReLU(r - Q) y, the paper's Eq. 6.
          const float relu = std::max(0.0f, r - q);
          rr += inv_k * ((q - r) * (q - r) + y[j] * y[j] + 2.0f * relu * y[j]) / static_cast<double>(n);
          gj += rr_coef_ * (2.0f * (q - r) - (r > q ? 2.0f * y[j] : 0.0f)) / static_cast<float>(n);
        } else {
          // (Q - r)^2 + y^2 + 2 (r - Q) y = (pred - r)^2, the authors' code.
          rr += inv_k * (pred - r) * (pred - r) / static_cast<double>(n);
          gj += rr_coef_ * 2.0f * (pred - r) / static_cast<float>(n);
        }
      }
      g[j] += inv_k * gj;
    }
    if (cql) {
      // entries: Q(s, a_u) - alpha log 0.5^A and Q(s, a_pi) - alpha log pi.
      nn::Matrix e(nu + np, n), de;
      const float uniform = alpha * static_cast<float>(act_dim_) * std::log(2.0f);
      const Eigen::Index base = n * (with_v ? 2 : 1);
      for (uint32_t m = 0; m < nu; ++m)
        for (Eigen::Index j = 0; j < n; ++j) e(m, j) = out[k][base + m * n + j] + uniform;
      for (uint32_t m = 0; m < np; ++m)
        for (Eigen::Index j = 0; j < n; ++j)
          e(nu + m, j) = out[k][base + (nu + m) * n + j] - alpha * lpp[m * n + j];
      double c = rl::cql_logsumexp(e, alpha, &de);
      for (uint32_t m = 0; m < nu + np; ++m)
        for (Eigen::Index j = 0; j < n; ++j) g[base + m * n + j] += inv_k * cql_coef_ * de(m, j);
      for (Eigen::Index j = 0; j < n; ++j) {
        c -= out[k][j] / static_cast<double>(n);
        g[j] -= inv_k * cql_coef_ / static_cast<float>(n);
      }
      cqlv += inv_k * c;
    }
  }
  const double loss = sqil ? sq : v0 + dm + rr_coef_ * rr + cql_coef_ * cqlv;
  if (!std::isfinite(loss))
    fail(LFD_E_NUMERIC, "learner '%s': critic loss became %g at step %llu; try lower learning "
         "rates", algorithm().c_str(), loss, static_cast<unsigned long long>(steps_));
  for (size_t k = 0; k < heads; ++k) {
    q_.head(k).zero_grad();
    q_.head(k).backward(dout[k]);
    if (apply) q_adam_[k].step(q_.head(k).params(), q_.head(k).grads());
  }
  losses_.critic = loss;
  losses_.dm = sqil ? sq : dm;
  losses_.rr = rr;
  losses_.cql = cqlv;
  losses_.v0 = v0;
  return loss;
}

double SoftQLearner::actor_step(const Batch& b, Rng& rng) {
  const Eigen::Index n = b.s.cols();
  const float alpha = temperature();
  nn::Matrix a, x;
  nn::RowVector lp;
  actor_.rsample(b.s, rng, &a, &lp);
  rl::stack_rows(b.s, a, &x);
  const size_t heads = q_.size();
  std::vector<nn::RowVector> out(heads);
  for (size_t k = 0; k < heads; ++k) out[k] = q_.head(k).forward(x).row(0);
  std::vector<nn::RowVector> dout(heads, nn::RowVector::Zero(n));
  double loss = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    size_t best = 0;
    for (size_t k = 1; k < heads; ++k)
      if (out[k][j] < out[best][j]) best = k;
    loss += (alpha * lp[j] - out[best][j]) / static_cast<double>(n);
    dout[best][j] = -1.0f / static_cast<float>(n);
  }
  nn::Matrix da = nn::Matrix::Zero(act_dim_, n), dx;
  for (size_t k = 0; k < heads; ++k) {
    q_.head(k).backward(dout[k], &dx);  // the critics' parameter gradients are discarded
    da += dx.bottomRows(act_dim_);
  }
  actor_.net().zero_grad();
  actor_.rsample_backward(da, nn::RowVector::Constant(n, alpha / static_cast<float>(n)));
  if (ema_kl_ && steps_ >= ema_kl_start_) {
    // The authors' extra term: coef * mean(log pi_ema(a_ema) - log pi(a_ema)),
    // a_ema the EMA actor's deterministic action.
    nn::Matrix eo, a_ema;
    ema_actor_.infer_batch(b.s, eo);
    nn::GaussianParams ep;
    nn::gaussian_params(actor_.head(), eo, nullptr, &ep);
    nn::gaussian_mode(ep, true, &a_ema);
    const nn::RowVector lpe = nn::gaussian_log_prob(ep, a_ema, true);
    const nn::RowVector lpa = actor_.log_prob(b.s, a_ema);
    loss += ema_kl_coef_ * (lpe - lpa).mean();
    actor_.log_prob_backward(nn::RowVector::Constant(n, -ema_kl_coef_ / static_cast<float>(n)));
  }
  actor_adam_.step(actor_.net().params(), actor_.net().grads());
  if (ema_kl_) ema_actor_.params() += ema_tau_ * (actor_.net().params() - ema_actor_.params());
  if (learn_alpha_) {
    // SAC's temperature loss -log alpha * mean(log pi + target entropy), target -|A|.
    nn::Vector g(1);
    g[0] = -static_cast<float>(lp.mean() - static_cast<double>(act_dim_));
    alpha_adam_.step(log_alpha_, g);
  }
  losses_.actor = loss;
  return loss;
}

void SoftQLearner::step() {
  Batch b;
  sample_batch(rng_, &b);
  critic_step(b, rng_, true);
  actor_step(b, rng_);
  q_.polyak(tau_);
  ++steps_;
}

void SoftQLearner::act(const float* obs, float* act) const {
  if (!prepared_) fail(LFD_E_STATE, "learner '%s' has no actor yet", algorithm().c_str());
  nn::Matrix x(obs_dim_, 1), a;
  d_.norm.apply(obs, x.data());
  actor_.mode(x, &a);
  rl::actions_from_unit(d_.act_space.low, d_.act_space.high, &a);
  std::copy(a.data(), a.data() + act_dim_, act);
}

double SoftQLearner::critic_loss_for_test(const Rng& rng, std::vector<nn::Vector>* grads) {
  prepare();
  if (!reward_ready_) fail(LFD_E_STATE, "critic_loss_for_test before the reference reward");
  Batch b;
  Rng r = rng;
  sample_batch(r, &b);
  const double loss = critic_step(b, r, false);
  if (grads) {
    grads->clear();
    for (size_t k = 0; k < q_.size(); ++k) grads->push_back(q_.head(k).grads());
  }
  return loss;
}

TrainReport SoftQLearner::iterate(uint64_t budget_left, ProgressReporter& progress) {
  prepare();
  started_ = true;
  TrainReport report;
  const uint64_t chunk = 1000;
  if (!reward_ready_) {
    progress.set_stage("reference reward");
    progress.set_names("reward loss", "");
    uint64_t n = std::min<uint64_t>(chunk, reward_opt_.steps - reward_.steps_done());
    if (budget_left > 0) n = std::min(n, budget_left);
    for (uint64_t i = 0; i < n; ++i) {
      losses_.reward = reward_.step(rng_);
      progress.report(steps_done(), losses_.reward, NAN);
    }
    if (reward_.finished()) finish_reward();
    report.loss = losses_.reward;
  } else {
    progress.set_stage(uses_reward() ? "soft-q" : "");
    progress.set_names("critic loss", "actor loss");
    {
      const CurveClock clock(curve_);  // paused at the end of the block, also by a throw
      uint64_t n = std::min<uint64_t>(chunk, max_steps_ - steps_);
      if (budget_left > 0) n = std::min(n, budget_left);
      for (uint64_t i = 0; i < n; ++i) {
        step();
        progress.report(steps_done(), losses_.critic, losses_.actor);
      }
      CurveRow row;
      row.steps = steps_;
      row.values = {losses_.critic, losses_.dm, losses_.rr, losses_.cql, losses_.v0,
                    losses_.actor, temperature()};
      if (curve_.enabled()) curve_.record(env_, row, [this] { return export_policy(); });
    }
    report.loss = losses_.critic;
    report.validation_loss = losses_.actor;
  }
  ++iteration_;
  report.finished = finished();
  report.iteration = iteration_;
  report.steps = steps_done();
  report.elapsed_seconds = progress.elapsed();
  return report;
}

PolicySnapshot SoftQLearner::export_policy() const {
  if (!prepared_ || steps_ == 0)
    fail(LFD_E_STATE, "learner '%s' has not been trained yet; call lfd_learner_train first",
         algorithm().c_str());
  PolicySnapshot s = offline_actor_snapshot(algorithm(), d_, actor_, resolved_, demos_, steps_);
  std::string lv;
  for (int32_t l : levels_) lv += (lv.empty() ? "" : ",") + std::to_string(l);
  s.metadata["levels"] = lv;
  if (uses_reward() && !reward_means_.empty()) {
    s.metadata["level_reward_means"] = join(reward_means_);
    s.metadata["level_weights"] = join(ReferenceReward::normalized(reward_means_));
  }
  return s;
}

void SoftQLearner::describe_state(StateArchive& ar) {
  ar.datasets(demos_);
  ar.item("prepared", prepared_);
  if (!prepared_) return;
  if (ar.loading()) {
    prepared_ = false;
    prepare();  // data, normalization, the networks' shapes
    started_ = true;
  }
  ar.item("steps", steps_);
  ar.item("iteration", iteration_);
  ar.rng("rng", rng_);
  if (uses_reward()) {
    reward_.describe(ar, "reward_");
    ar.item("reward_ready", reward_ready_);
    if (reward_ready_) {
      // Shown by `lfd info` on the checkpoint; recomputed from the reward when loading.
      std::string means = join(reward_means_), weights = join(ReferenceReward::normalized(reward_means_));
      ar.item("summary.level_reward_means", means);
      ar.item("summary.level_weights", weights);
      if (ar.loading()) finish_reward();
    }
  }
  ar.network("actor", actor_.net());
  ar.adam("actor_adam", actor_adam_);
  q_.describe(ar, "");
  for (size_t k = 0; k < q_adam_.size(); ++k) ar.adam("q" + std::to_string(k) + "_adam", q_adam_[k]);
  if (learn_alpha_) {
    ar.item("log_alpha", log_alpha_, 1);
    ar.adam("alpha_adam", alpha_adam_);
  }
  if (ema_kl_) ar.network("ema_actor", ema_actor_);
  ar.item("loss_critic", losses_.critic);
  ar.item("loss_actor", losses_.actor);
  ar.item("loss_reward", losses_.reward);
  if (curve_.enabled()) ar.nested("curve.", [&](StateArchive& a) { curve_.describe(a); });
}

}  // namespace lfd
