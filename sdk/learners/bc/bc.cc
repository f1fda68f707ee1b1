#include "learners/bc/bc.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "data/dataset_io.h"
#include "nn/categorical.h"
#include "nn/gaussian.h"
#include "nn/losses.h"
#include "learners/snapshot_metadata.h"

namespace lfd {
namespace {

const char* kOwner = "learner 'bc'";

Activation parse_activation(const std::string& s) {
  return s == "tanh" ? Activation::kTanh : Activation::kRelu;
}

std::map<int32_t, double> parse_level_weights(const std::vector<double>& w) {
  std::map<int32_t, double> out;
  for (size_t i = 0; i < w.size(); ++i) {
    if (!(w[i] >= 0.0))
      fail(LFD_E_CONFIG, "%s: 'level_weights' entry %zu is %g; weights must be >= 0", kOwner, i,
           w[i]);
    out[static_cast<int32_t>(i)] = w[i];
  }
  return out;
}

}  // namespace

BcLearner::BcLearner(const Config& cfg) {
  ConfigReader r(cfg, kOwner);
  loss_name_ = r.get_choice("loss", "auto", {"auto", "mse", "gaussian_nll", "cross_entropy"});
  for (int64_t h : r.get_int_list("hidden", {256, 256}, 1, 8192))
    hidden_.push_back(static_cast<uint32_t>(h));
  activation_ = parse_activation(r.get_choice("activation", "relu", {"relu", "tanh"}));
  layer_norm_ = r.get_bool("layer_norm", false);
  adam_opt_.lr = static_cast<float>(r.get_double("lr", 1e-3, 1e-8, 1.0));
  adam_opt_.weight_decay = static_cast<float>(r.get_double("weight_decay", 0.0, 0.0, 1.0));
  adam_opt_.max_grad_norm = static_cast<float>(r.get_double("max_grad_norm", 0.0, 0.0, 1e6));
  batch_size_ = static_cast<uint32_t>(r.get_int("batch_size", 256, 1, 1 << 20));
  max_steps_ = static_cast<uint64_t>(r.get_int("steps", 20000, 1, int64_t{1} << 40));
  val_fraction_ = r.get_double("validation_fraction", 0.1, 0.0, 0.5);
  patience_ = static_cast<uint32_t>(r.get_int("patience", 20, 1, 1000000));
  entropy_coef_ = r.get_double("entropy_coef", 1e-3, 0.0, 10.0);
  state_std_ = r.get_choice("log_std", "free", {"free", "state"}) == "state";
  log_std_init_ = r.get_double("log_std_init", -0.5, -20.0, 5.0);
  log_std_min_ = r.get_double("log_std_min", -5.0, -20.0, 5.0);
  log_std_max_ = r.get_double("log_std_max", 2.0, -20.0, 5.0);
  if (log_std_min_ >= log_std_max_)
    fail(LFD_E_CONFIG, "%s: 'log_std_min' (%g) must be below 'log_std_max' (%g)", kOwner,
         log_std_min_, log_std_max_);
  squash_opt_ = r.get_choice("squash", "auto", {"auto", "tanh", "none"});
  normalize_obs_ = r.get_bool("normalize_obs", true);
  level_weights_ = parse_level_weights(r.get_double_list("level_weights", {}));
  levels_ = r.get_int_list("levels", {}, -1, 1000);
  seed_ = static_cast<uint64_t>(r.get_int("seed", 0, 0, INT64_MAX));
  curve_opt_ = read_curve_options(r, /*only_if_given=*/true);
  r.finish();
  resolved_ = r.resolved();
  rng_.seed_with(seed_);
  curve_ = CurveRecorder(curve_opt_, {"train_loss", "validation_loss", "best_validation_loss"});
}

void BcLearner::record_curve(double train_loss, double validation_loss) {
  if (!curve_.enabled()) return;
  CurveRow row;
  row.steps = steps_;
  row.values = {train_loss, validation_loss, best_val_};
  // Evaluations (every eval_every gradient steps) need the env given to
  // lfd_learner_set_env; without one their cells stay empty.
  curve_.record(env_, row, [this] { return export_policy(); });
}

void BcLearner::prepare() {
  if (prepared_) return;
  if (demos_.empty())
    fail(LFD_E_STATE, "%s has no demonstrations; call lfd_learner_add_demonstrations first",
         kOwner);
  const Dataset& first = demos_.front();
  obs_dim_ = first.obs_dim();
  act_space_ = first.action_space();
  for (const auto& d : demos_)
    if (act_space_.low.empty() && !d.action_space().low.empty()) act_space_ = d.action_space();
  const bool discrete = act_space_.is_discrete();

  if (loss_name_ == "auto")
    loss_ = discrete ? Loss::kCrossEntropy : Loss::kMse;
  else if (loss_name_ == "mse")
    loss_ = Loss::kMse;
  else if (loss_name_ == "gaussian_nll")
    loss_ = Loss::kGaussianNll;
  else
    loss_ = Loss::kCrossEntropy;
  if (discrete != (loss_ == Loss::kCrossEntropy))
    fail(LFD_E_CONFIG, "%s: loss '%s' does not fit %s actions (use %s)", kOwner,
         loss_name_.c_str(), act_space_.describe().c_str(),
         discrete ? "cross_entropy" : "mse or gaussian_nll");
  squash_ = !discrete && (squash_opt_ == "tanh" || (squash_opt_ == "auto" && act_space_.bounded()));
  if (squash_ && !act_space_.bounded())
    fail(LFD_E_CONFIG,
         "%s: squash=tanh needs finite action bounds, which the dataset lacks (give them with "
         "lfd_dataset_set_action_bounds, or make the dataset with lfd_dataset_create_for_env)",
         kOwner);

  Rng rng(seed_);
  data_ = Transitions::from(demos_);
  const size_t n = data_.size();
  // Transitions of the selected levels.
  std::vector<uint32_t> pool;
  pool.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    bool keep = levels_.empty();
    for (int64_t l : levels_) keep = keep || l == data_.level[i];
    if (keep) pool.push_back(static_cast<uint32_t>(i));
  }
  if (pool.empty()) fail(LFD_E_STATE, "%s: no transition has one of the selected 'levels'", kOwner);

  // Validation split: whole episodes when there are enough, else transitions.
  std::vector<uint8_t> is_val(n, 0);
  if (val_fraction_ > 0.0) {
    std::vector<uint32_t> eps;
    for (uint32_t i : pool)
      if (eps.empty() || eps.back() != data_.episode[i]) eps.push_back(data_.episode[i]);
    if (eps.size() >= 5) {
      EpochSampler s(eps);
      s.shuffle(rng);
      const size_t k = std::max<size_t>(1, static_cast<size_t>(std::lround(val_fraction_ * eps.size())));
      std::vector<uint8_t> val_ep(data_.num_episodes(), 0);
      for (size_t j = 0; j < k; ++j) val_ep[s.order()[j]] = 1;
      for (uint32_t i : pool) is_val[i] = val_ep[data_.episode[i]];
    } else if (pool.size() >= 20) {
      EpochSampler s(pool);
      s.shuffle(rng);
      const size_t k = std::max<size_t>(1, static_cast<size_t>(std::lround(val_fraction_ * pool.size())));
      for (size_t j = 0; j < k; ++j) is_val[s.order()[j]] = 1;
    }
  }
  std::vector<uint32_t> train_idx;
  val_idx_.clear();
  for (uint32_t i : pool) (is_val[i] ? val_idx_ : train_idx).push_back(i);
  // A replica samples its own shard: every size-th training transition from
  // its rank on, shards of equal length (the shorter ones wrap around once),
  // so every rank takes the same number of steps per epoch.
  const uint32_t ranks = replica_size_;
  std::vector<uint32_t> all_train;  // a replica's whole training set, for the normalizer
  if (ranks > 1 && !train_idx.empty()) {
    const size_t len = (train_idx.size() + ranks - 1) / ranks;
    std::vector<uint32_t> shard(len);
    for (size_t j = 0; j < len; ++j)
      shard[j] = train_idx[(replica_rank_ + j * ranks) % train_idx.size()];
    all_train = std::move(train_idx);
    train_idx = std::move(shard);
  }

  // Observation normalizer from the training observations; applied once here.
  norm_ = RunningNormalizer(obs_dim_);
  if (normalize_obs_) {
    const std::vector<uint32_t>& all = ranks > 1 ? all_train : train_idx;
    std::vector<float> rows(static_cast<size_t>(all.size()) * obs_dim_);
    for (size_t j = 0; j < all.size(); ++j)
      std::copy(data_.obs.col(all[j]).data(), data_.obs.col(all[j]).data() + obs_dim_,
                rows.data() + j * obs_dim_);
    norm_.update(rows.data(), all.size());
    for (Eigen::Index c = 0; c < data_.obs.cols(); ++c)
      norm_.apply(data_.obs.col(c).data(), data_.obs.col(c).data());
  }
  // Targets: squashed actions live in [-1, 1].
  if (squash_) {
    for (Eigen::Index c = 0; c < data_.act.cols(); ++c)
      for (uint32_t d = 0; d < act_space_.dim; ++d) {
        const float lo = act_space_.low[d], hi = act_space_.high[d];
        float v = 2.0f * (data_.act(d, c) - lo) / (hi - lo) - 1.0f;
        data_.act(d, c) = std::min(1.0f, std::max(-1.0f, v));
      }
  }
  weights_.clear();
  if (!level_weights_.empty()) {
    weights_.assign(n, 1.0f);
    for (size_t i = 0; i < n; ++i) {
      auto it = level_weights_.find(data_.level[i]);
      if (it != level_weights_.end()) weights_[i] = static_cast<float>(it->second);
    }
  }

  nn::MlpSpec spec;
  spec.input_dim = obs_dim_;
  spec.hidden = hidden_;
  spec.activation = activation_;
  spec.layer_norm = layer_norm_;
  const uint32_t a = act_space_.dim;
  spec.output_dim = loss_ == Loss::kCrossEntropy ? act_space_.n
                    : (loss_ == Loss::kGaussianNll && state_std_) ? 2 * a
                                                                  : a;
  spec.output_init_scale = 0.01f;
  rng_.seed_with(seed_ ^ 0x9E3779B97F4A7C15ull);
  pi_ = nn::Mlp(spec, rng_);
  adam_ = nn::Adam(pi_.num_params(), adam_opt_);
  if (loss_ == Loss::kGaussianNll && !state_std_) {
    log_std_ = nn::Vector::Constant(a, static_cast<float>(log_std_init_));
    log_std_grad_ = nn::Vector::Zero(a);
    adam_log_std_ = nn::Adam(a, adam_opt_);
  }
  // A replica's own minibatch order (the parameters come from rank 0).
  if (replica_rank_ > 0) rng_.seed_with(rank_seed(seed_ ^ 0x9E3779B97F4A7C15ull, replica_rank_));
  sampler_ = EpochSampler(train_idx);
  sampler_.shuffle(rng_);
  prepared_ = true;
}

double BcLearner::batch_loss(const uint32_t* idx, size_t n, bool train) {
  gather_columns(data_.obs, idx, n, xb_);
  gather_columns(data_.act, idx, n, ab_);
  const nn::Vector* w = nullptr;
  if (!weights_.empty()) {
    wb_.resize(static_cast<Eigen::Index>(n));
    for (size_t i = 0; i < n; ++i) wb_[i] = weights_[idx[i]];
    if (wb_.sum() <= 0.0f) return 0.0;  // every sample weighted out
    w = &wb_;
  }
  const nn::Matrix& out = pi_.forward(xb_);
  nn::Matrix* g = train ? &grad_ : nullptr;
  double loss = 0;
  switch (loss_) {
    case Loss::kMse:
      if (squash_) {
        target_ = out.array().tanh().matrix();
        loss = nn::mse_loss(target_, ab_, w, g);
        if (train) grad_.array() *= 1.0f - target_.array().square();
      } else {
        loss = nn::mse_loss(out, ab_, w, g);
      }
      break;
    case Loss::kGaussianNll: {
      nn::GaussianSpec gs;
      gs.act_dim = act_space_.dim;
      gs.state_dependent_std = state_std_;
      gs.tanh_squash = squash_;
      gs.log_std_min = static_cast<float>(log_std_min_);
      gs.log_std_max = static_cast<float>(log_std_max_);
      loss = nn::gaussian_nll_loss(gs, out, state_std_ ? nullptr : &log_std_, ab_, w,
                                   static_cast<float>(entropy_coef_), g,
                                   train && !state_std_ ? &log_std_grad_ : nullptr);
      break;
    }
    case Loss::kCrossEntropy:
      labels_.resize(n);
      for (size_t i = 0; i < n; ++i) labels_[i] = static_cast<int32_t>(ab_(0, static_cast<Eigen::Index>(i)));
      loss = nn::categorical_xent(out, labels_, w, static_cast<float>(entropy_coef_), g);
      break;
  }
  if (train && std::isfinite(loss)) {
    pi_.zero_grad();
    pi_.backward(grad_);
  }
  return loss;
}

double BcLearner::validation_loss() {
  double sum = 0, wsum = 0;
  const size_t chunk = 4096;
  for (size_t s = 0; s < val_idx_.size(); s += chunk) {
    const size_t n = std::min(chunk, val_idx_.size() - s);
    double wn = static_cast<double>(n);
    if (!weights_.empty()) {
      wn = 0;
      for (size_t i = 0; i < n; ++i) wn += weights_[val_idx_[s + i]];
      if (wn <= 0) continue;
    }
    sum += batch_loss(val_idx_.data() + s, n, false) * wn;
    wsum += wn;
  }
  return wsum > 0 ? sum / wsum : NAN;
}

bool BcLearner::finished() const {
  if (!prepared_) return false;
  if (steps_ >= max_steps_) return true;
  return !val_idx_.empty() && bad_epochs_ >= patience_;
}

void BcLearner::end_epoch(TrainReport& report) {
  last_train_loss_ = epoch_batches_ ? epoch_loss_sum_ / static_cast<double>(epoch_batches_) : NAN;
  epoch_loss_sum_ = 0;
  epoch_batches_ = 0;
  ++iteration_;
  if (!val_idx_.empty()) {
    const double v = validation_loss();
    report.validation_loss = v;
    if (!has_best_ || v < best_val_) {
      best_val_ = v;
      best_params_ = pi_.params();
      best_log_std_ = log_std_;
      has_best_ = true;
      bad_epochs_ = 0;
    } else {
      ++bad_epochs_;
    }
  } else {
    best_params_ = pi_.params();
    best_log_std_ = log_std_;
    has_best_ = true;
  }
  sampler_.shuffle(rng_);
}

void BcLearner::sync_replicas() {
  if (replicas_synced_) return;
  check_replica_config();
  const auto data_ok = [&] {
    coll_->check_identical(data_.obs.data(), static_cast<size_t>(data_.obs.size()),
                           "the demonstrations' observations (every rank needs the same "
                           "demonstrations; each samples its own shard)");
    coll_->check_identical(data_.act.data(), static_cast<size_t>(data_.act.size()),
                           "the demonstrations' actions");
  };
  data_ok();
  if (steps_ == 0) {
    coll_->broadcast_from_root(pi_.params().data(), pi_.num_params(), "initial bc parameters");
    if (log_std_.size())
      coll_->broadcast_from_root(log_std_.data(), static_cast<size_t>(log_std_.size()),
                                 "initial bc log-std");
  } else {
    coll_->check_identical(pi_.params().data(), pi_.num_params(),
                           "the bc parameters at the first iteration of this process");
  }
  replicas_synced_ = true;
}

double BcLearner::step_loss(const uint32_t* idx, size_t n, std::exception_ptr pending) {
  if (!coll_->distributed()) return batch_loss(idx, n, true);
  std::exception_ptr err = pending;
  double loss = NAN;
  if (!err) {
    try {
      loss = batch_loss(idx, n, true);
    } catch (...) {
      err = std::current_exception();
    }
  }
  const size_t np = pi_.num_params(), nl = static_cast<size_t>(log_std_.size());
  reduce_.resize(np + nl + 1);
  std::copy(pi_.grads().data(), pi_.grads().data() + np, reduce_.begin());
  if (nl) std::copy(log_std_grad_.data(), log_std_grad_.data() + nl, reduce_.begin() + np);
  reduce_[np + nl] = static_cast<float>(loss);
  coll_->sum_agreed(reduce_, err, "a bc gradient step");
  const float inv = 1.0f / static_cast<float>(coll_->size());
  for (size_t i = 0; i < np; ++i) pi_.grads()[static_cast<Eigen::Index>(i)] = reduce_[i] * inv;
  for (size_t i = 0; i < nl; ++i)
    log_std_grad_[static_cast<Eigen::Index>(i)] = reduce_[np + i] * inv;
  return static_cast<double>(reduce_[np + nl] * inv);
}

void BcLearner::finish_iteration(double train_loss, double validation_loss, bool record) {
  std::exception_ptr err;
  try {
    if (record && coll_->rank() == 0) record_curve(train_loss, validation_loss);
  } catch (...) {
    err = std::current_exception();
  }
  if (coll_->distributed())
    coll_->check_identical(pi_.params().data(), pi_.num_params(),
                           "the bc parameters after an iteration", err);
  else if (err)
    std::rethrow_exception(err);
}

TrainReport BcLearner::iterate(uint64_t budget_left, ProgressReporter& progress) {
  if (coll_->distributed()) {
    coll_->agreed("the start of a bc iteration (preparing the data and networks)",
                  [&] { prepare(); });
    sync_replicas();
  } else {
    prepare();
  }
  started_ = true;
  progress.set_names("loss", "best validation loss");
  TrainReport report;
  if (sampler_.epoch_done()) sampler_.shuffle(rng_);
  const CurveClock clock(curve_);
  const nn::Vector start_params = pi_.params();
  const uint64_t start_steps = steps_;
  std::exception_ptr pending;  // a replica's cancel, agreed on at the next step
  while (!sampler_.epoch_done() && steps_ < max_steps_ &&
         (budget_left == 0 || steps_ - start_steps < budget_left)) {
    const uint32_t* idx;
    const size_t n = sampler_.next(batch_size_, &idx);
    const double loss = step_loss(idx, n, pending);
    if (!std::isfinite(loss)) {
      pi_.params() = start_params;
      adam_ = nn::Adam(pi_.num_params(), adam_opt_);
      fail(LFD_E_NUMERIC,
           "%s: training loss became %g at step %llu; parameters rolled back to the start of "
           "the epoch (try a lower 'lr' or 'max_grad_norm')",
           kOwner, loss, static_cast<unsigned long long>(steps_));
    }
    adam_.step(pi_.params(), pi_.grads());
    if (log_std_.size()) {
      adam_log_std_.step(log_std_, log_std_grad_);
      log_std_ = log_std_.cwiseMax(static_cast<float>(log_std_min_))
                     .cwiseMin(static_cast<float>(log_std_max_));
    }
    ++steps_;
    epoch_loss_sum_ += loss;
    ++epoch_batches_;
    if (!coll_->distributed()) {
      progress.report(steps_, loss, best_val_);
    } else {
      // A cancel on one rank stops every rank at the next step's agreement.
      try {
        progress.report(steps_, loss, best_val_);
      } catch (...) {
        pending = std::current_exception();
      }
    }
  }
  if (coll_->distributed()) coll_->agree(pending, "the end of a bc iteration");
  if (sampler_.epoch_done()) {
    end_epoch(report);
    finish_iteration(last_train_loss_, report.validation_loss, true);
  } else if (finished() && epoch_batches_ > 0) {
    // The budget ended mid-epoch: the partial epoch's mean, no validation.
    finish_iteration(epoch_loss_sum_ / static_cast<double>(epoch_batches_), NAN, true);
  } else {
    finish_iteration(NAN, NAN, false);
  }
  report.finished = finished();
  report.iteration = iteration_;
  report.steps = steps_;
  report.loss = last_train_loss_;
  if (std::isnan(report.validation_loss)) report.validation_loss = best_val_;
  report.elapsed_seconds = progress.elapsed();
  return report;
}

PolicySnapshot BcLearner::export_policy() const {
  if (!prepared_ || steps_ == 0)
    fail(LFD_E_STATE, "%s has not been trained yet; call lfd_learner_train first", kOwner);
  PolicySnapshot s;
  s.algorithm = "bc";
  s.obs_dim = obs_dim_;
  s.act_space = act_space_;
  s.fields = demos_.front().fields();
  if (normalize_obs_) {
    s.obs_shift = norm_.shift();
    s.obs_scale = norm_.scale();
    s.obs_clip = static_cast<float>(norm_.clip());
  }
  nn::Mlp net = pi_;
  if (has_best_) net.params() = best_params_;
  s.networks.push_back(net.to_data("pi"));
  s.squash = squash_ ? Squash::kTanh : Squash::kNone;
  switch (loss_) {
    case Loss::kMse:
      s.head = HeadKind::kDeterministic;
      s.act_kind = LFD_ACT_MEAN;
      break;
    case Loss::kGaussianNll:
      s.head = state_std_ ? HeadKind::kGaussianStateStd : HeadKind::kGaussian;
      if (!state_std_) {
        const nn::Vector& ls = has_best_ ? best_log_std_ : log_std_;
        s.log_std.assign(ls.data(), ls.data() + ls.size());
      }
      s.act_kind = LFD_ACT_MEAN;
      break;
    case Loss::kCrossEntropy:
      s.head = HeadKind::kCategorical;
      s.act_kind = LFD_ACT_ARGMAX;
      break;
  }
  set_common_metadata(resolved_, &s);
  set_demos_metadata(demos_, &s);
  s.metadata["train_steps"] = std::to_string(steps_);
  if (!std::isnan(best_val_)) s.metadata["validation_loss"] = strformat("%.6g", best_val_);
  return s;
}

void BcLearner::describe_state(StateArchive& ar) {
  ar.datasets(demos_);
  ar.item("prepared", prepared_);
  if (!prepared_) return;
  if (ar.loading()) {
    prepared_ = false;
    prepare();  // data, split, normalizer and the networks' shapes
    started_ = true;
  }
  // lfd 1.1's layout: counters and scalars packed.
  uint64_t adam_t = adam_.t(), ls_t = log_std_.size() ? adam_log_std_.t() : 0;
  ar.pack("counters", steps_, iteration_, bad_epochs_, adam_t, ls_t, has_best_, epoch_batches_);
  ar.pack("scalars", best_val_, last_train_loss_, epoch_loss_sum_);
  ar.network("pi", pi_);
  nn::Vector best = has_best_ ? best_params_ : nn::Vector();
  ar.item("best_params", best, has_best_ ? pi_.num_params() : 0);
  ar.adam("adam", adam_, adam_t);
  const size_t ls = static_cast<size_t>(log_std_.size());
  ar.item("log_std", log_std_, ls);
  ar.item("best_log_std", best_log_std_, has_best_ ? ls : 0);
  if (ls) ar.adam("adam_ls", adam_log_std_, ls_t);
  ar.rng("rng", rng_);
  sampler_.describe(ar, "epoch_order", "epoch_pos");
  if (ar.loading()) best_params_ = best;
  if (curve_.enabled()) ar.nested("curve.", [&](StateArchive& a) { curve_.describe(a); });
}

}  // namespace lfd
