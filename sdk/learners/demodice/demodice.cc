#include "learners/demodice/demodice.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"
#include "nn/gradient_penalty.h"
#include "rl/q_ensemble.h"

namespace lfd {
namespace {

const char* kOwner = "learner 'demodice'";
constexpr uint64_t kNetSalt = 0x4445'4D4F'4449'4345ull;
constexpr float kEps = 1e-3f;  // the offsets of the authors' log-ratio

float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }
float softplus(float x) { return std::max(x, 0.0f) + std::log1p(std::exp(-std::fabs(x))); }

// l(c) = log(1 / (sigmoid(c) + eps) - 1 + eps), about -log(d_E / d_U); r = -l.
float log_ratio_neg(float c) {
  const float p = sigmoid(c);
  return std::log(1.0f / (p + kEps) - 1.0f + kEps);
}
float log_ratio_neg_grad(float c) {
  const float p = sigmoid(c);
  const float q = 1.0f / (p + kEps) - 1.0f + kEps;
  return (1.0f / q) * (-1.0f / ((p + kEps) * (p + kEps))) * p * (1.0f - p);
}

void gather(const nn::Matrix& src, const std::vector<uint32_t>& idx, nn::Matrix* dst) {
  gather_columns(src, idx.data(), idx.size(), *dst);
}

// Per column u ~ U[0, 1]: u a + (1 - u) b.
nn::Matrix interpolate(const nn::Matrix& a, const nn::Matrix& b, Rng& rng) {
  nn::Matrix out(a.rows(), a.cols());
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    const float u = static_cast<float>(rng.uniform());
    out.col(j) = u * a.col(j) + (1.0f - u) * b.col(j);
  }
  return out;
}

nn::Mlp scalar_net(uint32_t in, const std::vector<uint32_t>& hidden, Rng& rng) {
  nn::MlpSpec s;
  s.input_dim = in;
  s.hidden = hidden;
  s.activation = Activation::kRelu;
  s.output_dim = 1;
  return nn::Mlp(s, rng);
}

}  // namespace

DemoDiceLearner::DemoDiceLearner(const Config& cfg) {
  ConfigReader r(cfg, kOwner);
  hidden_.clear();
  for (int64_t h : r.get_int_list("hidden", {256, 256}, 1, 8192))
    hidden_.push_back(static_cast<uint32_t>(h));
  lr_ = static_cast<float>(r.get_double("lr", 3e-4, 1e-8, 1.0));
  gamma_ = static_cast<float>(r.get_double("gamma", 0.99, 0.0, 0.9999));
  alpha_ = static_cast<float>(r.get_double("alpha", 0.0, 0.0, 1e6));
  gp_c_ = static_cast<float>(r.get_double("cost_grad_penalty", 0.1, 0.0, 1e6));
  gp_nu_ = static_cast<float>(r.get_double("nu_grad_penalty", 1e-4, 0.0, 1e6));
  batch_ = static_cast<uint32_t>(r.get_int("batch_size", 512, 1, 1 << 20));
  max_steps_ = static_cast<uint64_t>(r.get_int("steps", 2000000, 1, int64_t{1} << 40));
  seed_ = static_cast<uint64_t>(r.get_int("seed", 0, 0, int64_t{1} << 52));
  curve_opt_ = read_curve_options(r);
  r.finish();
  resolved_ = r.resolved();
  curve_ = CurveRecorder(curve_opt_, {"cost_loss", "nu_loss", "actor_loss"});
  rng_.seed_with(seed_);
}

void DemoDiceLearner::prepare() {
  if (prepared_) return;
  std::set<int32_t> present;
  for (const Dataset& ds : demos_)
    for (const Episode& ep : ds.episodes()) present.insert(ep.quality_level);
  const std::vector<int32_t> levels(present.begin(), present.end());
  // Statistics of the imperfect (union) set, as the authors' code.
  d_ = make_offline_actor_data(demos_, {}, kOwner);
  if (levels.size() < 2)
    fail(LFD_E_STATE, "%s needs an expert level and at least one other (the demonstrations have "
         "%zu level%s)", kOwner, levels.size(), levels.size() == 1 ? "" : "s");
  expert_ = LevelSampler(d_.data.level, {levels[0]});
  union_ = LevelSampler(d_.data.level, levels);
  initial_.clear();
  for (size_t c = 0; c < d_.data.size(); ++c)
    if (d_.data.step[c] == 0) initial_.push_back(static_cast<uint32_t>(c));
  Rng init(seed_ ^ kNetSalt);
  rl::SquashedActorSpec as;
  as.obs_dim = d_.obs_dim;
  as.act_dim = d_.act_dim;
  as.hidden = hidden_;
  actor_ = rl::SquashedGaussianActor(as, init);
  cost_ = scalar_net(d_.obs_dim + d_.act_dim, hidden_, init);
  nu_ = scalar_net(d_.obs_dim, hidden_, init);
  nn::Adam::Options ao;
  ao.lr = lr_;
  actor_adam_ = nn::Adam(actor_.net().num_params(), ao);
  cost_adam_ = nn::Adam(cost_.num_params(), ao);
  nu_adam_ = nn::Adam(nu_.num_params(), ao);
  prepared_ = true;
}

void DemoDiceLearner::step() {
  const Transitions& t = d_.data;
  std::vector<uint32_t> ie, iu, rank, i0;
  expert_.sample_pooled(batch_, rng_, &ie, &rank);
  union_.sample_pooled(batch_, rng_, &iu, &rank);
  for (uint32_t j = 0; j < batch_; ++j) i0.push_back(initial_[rng_.uniform_int(initial_.size())]);
  nn::Matrix se, ae, s2e, su, au, s2u, s0;
  gather(t.obs, ie, &se);
  gather(t.act, ie, &ae);
  gather(t.next_obs, ie, &s2e);
  gather(t.obs, iu, &su);
  gather(t.act, iu, &au);
  gather(t.next_obs, iu, &s2u);
  gather(t.obs, i0, &s0);
  const Eigen::Index n = static_cast<Eigen::Index>(batch_);
  const float fn = static_cast<float>(batch_);
  nn::Matrix xe, xu;
  rl::stack_rows(se, ae, &xe);
  rl::stack_rows(su, au, &xu);

  // The reward and the advantage from the networks before this step's update
  // (the authors' step applies all gradients together).
  nn::Matrix cu, nus, nus2;
  cost_.infer_batch(xu, cu);
  nu_.infer_batch(su, nus);
  nu_.infer_batch(s2u, nus2);
  nn::RowVector adv(n);
  for (Eigen::Index j = 0; j < n; ++j)
    adv[j] = -log_ratio_neg(cu(0, j)) + gamma_ * nus2(0, j) - nus(0, j);

  // Discriminator: GAN loss (expert real, union fake) + one-centred gradient
  // penalty on l(c) at expert/union and union/shuffled-union interpolates.
  {
    nn::Matrix x(xe.rows(), 2 * n);
    x.leftCols(n) = xe;
    x.rightCols(n) = xu;
    const nn::Matrix& c = cost_.forward(x);
    nn::Matrix g(1, 2 * n);
    double loss = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      loss += (softplus(-c(0, j)) + softplus(c(0, n + j))) / fn;
      g(0, j) = -(1.0f - sigmoid(c(0, j))) / fn;
      g(0, n + j) = sigmoid(c(0, n + j)) / fn;
    }
    cost_.zero_grad();
    cost_.backward(g);
    nn::Matrix shuffled(xu.rows(), n);
    for (Eigen::Index j = 0; j < n; ++j) shuffled.col(j) = xu.col(static_cast<Eigen::Index>(rng_.uniform_int(n)));
    nn::Matrix pts(xe.rows(), 2 * n);
    pts.leftCols(n) = interpolate(xe, xu, rng_);
    pts.rightCols(n) = interpolate(shuffled, xu, rng_);
    if (gp_c_ > 0) loss += nn::input_gradient_penalty(cost_, pts, gp_c_, true, &log_ratio_neg_grad);
    cost_adam_.step(cost_.params(), cost_.grads());
    last_c_loss_ = loss;
  }

  // nu: (1 + alpha) logsumexp_batch(A / (1 + alpha)) + (1 - gamma) mean nu(s0)
  // + a squared gradient penalty at union states and expert/union interpolates.
  {
    const float temp = 1.0f + alpha_;
    nn::Matrix x(d_.obs_dim, 3 * n);
    x.leftCols(n) = su;
    x.middleCols(n, n) = s2u;
    x.rightCols(n) = s0;
    const nn::Matrix& v = nu_.forward(x);
    nn::RowVector a(n);
    for (Eigen::Index j = 0; j < n; ++j)
      a[j] = -log_ratio_neg(cu(0, j)) + gamma_ * v(0, n + j) - v(0, j);
    const float mx = (a / temp).maxCoeff();
    const Eigen::ArrayXf e = ((a / temp).array() - mx).exp();
    const double sum = static_cast<double>(e.sum());
    double loss = temp * (static_cast<double>(mx) + std::log(sum));
    nn::Matrix g = nn::Matrix::Zero(1, 3 * n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const float soft = static_cast<float>(e[j] / sum);  // d lse / d A_j, times temp / temp
      g(0, j) += -soft;
      g(0, n + j) += gamma_ * soft;
      loss += (1.0 - gamma_) * v(0, 2 * n + j) / static_cast<double>(n);
      g(0, 2 * n + j) += (1.0f - gamma_) / fn;
    }
    nu_.zero_grad();
    nu_.backward(g);
    if (gp_nu_ > 0) {
      nn::Matrix pts(d_.obs_dim, 3 * n);
      pts.leftCols(n) = su;
      pts.middleCols(n, n) = interpolate(se, su, rng_);
      pts.rightCols(n) = interpolate(s2e, s2u, rng_);
      loss += nn::input_gradient_penalty(nu_, pts, gp_nu_, false);
    }
    if (!std::isfinite(loss))
      fail(LFD_E_NUMERIC, "%s: nu loss became %g at step %llu; try a lower 'lr'", kOwner, loss,
           static_cast<unsigned long long>(steps_));
    nu_adam_.step(nu_.params(), nu_.grads());
    last_nu_loss_ = loss;
  }

  // Policy: weighted BC on D_U, w = exp((A - max A) / (1 + alpha)) / mean.
  {
    const float temp = 1.0f + alpha_;
    nn::RowVector w = ((adv.array() - adv.maxCoeff()) / temp).exp().matrix();
    w /= w.mean();
    actor_.net().zero_grad();
    const nn::RowVector lp = actor_.log_prob(su, au);
    last_actor_loss_ = -(w.array() * lp.array()).mean();
    actor_.log_prob_backward((-w / fn).eval());
    actor_adam_.step(actor_.net().params(), actor_.net().grads());
  }
  ++steps_;
}

void DemoDiceLearner::mean_reward(double* expert, double* other) const {
  double se = 0, so = 0;
  size_t ne = 0, no = 0;
  nn::Matrix x, c;
  rl::stack_rows(d_.data.obs, d_.data.act, &x);
  cost_.infer_batch(x, c);
  const std::vector<uint32_t>& e = expert_.members(0);
  std::vector<uint8_t> is_expert(d_.data.size(), 0);
  for (uint32_t k : e) is_expert[k] = 1;
  for (size_t j = 0; j < d_.data.size(); ++j) {
    const double r = -log_ratio_neg(c(0, static_cast<Eigen::Index>(j)));
    if (is_expert[j]) {
      se += r;
      ++ne;
    } else {
      so += r;
      ++no;
    }
  }
  *expert = ne ? se / static_cast<double>(ne) : NAN;
  *other = no ? so / static_cast<double>(no) : NAN;
}

TrainReport DemoDiceLearner::iterate(uint64_t budget_left, ProgressReporter& progress) {
  prepare();
  started_ = true;
  progress.set_names("actor loss", "nu loss");
  {
    const CurveClock clock(curve_);  // paused at the end of the block, also by a throw
    uint64_t n = std::min<uint64_t>(1000, max_steps_ - steps_);
    if (budget_left > 0) n = std::min(n, budget_left);
    for (uint64_t i = 0; i < n; ++i) {
      step();
      progress.report(steps_, last_actor_loss_, last_nu_loss_);
    }
    if (curve_.enabled()) {
      CurveRow row;
      row.steps = steps_;
      row.values = {last_c_loss_, last_nu_loss_, last_actor_loss_};
      curve_.record(env_, row, [this] { return export_policy(); });
    }
  }
  ++iteration_;
  TrainReport report;
  report.finished = finished();
  report.iteration = iteration_;
  report.steps = steps_;
  report.loss = last_actor_loss_;
  report.validation_loss = last_nu_loss_;
  report.elapsed_seconds = progress.elapsed();
  return report;
}

PolicySnapshot DemoDiceLearner::export_policy() const {
  if (!prepared_ || steps_ == 0)
    fail(LFD_E_STATE, "%s has not been trained yet; call lfd_learner_train first", kOwner);
  return offline_actor_snapshot("demodice", d_, actor_, resolved_, demos_, steps_);
}

void DemoDiceLearner::describe_state(StateArchive& ar) {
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
  ar.network("cost", cost_);
  ar.network("nu", nu_);
  ar.adam("actor_adam", actor_adam_);
  ar.adam("cost_adam", cost_adam_);
  ar.adam("nu_adam", nu_adam_);
  ar.item("cost_loss", last_c_loss_);
  ar.item("nu_loss", last_nu_loss_);
  ar.item("actor_loss", last_actor_loss_);
  if (curve_.enabled()) ar.nested("curve.", [&](StateArchive& a) { curve_.describe(a); });
}

}  // namespace lfd
