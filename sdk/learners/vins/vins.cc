#include "learners/vins/vins.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"
#include "core/text.h"
#include "nn/affine_fold.h"
#include "nn/losses.h"

namespace lfd {
namespace {

const char* kOwner = "learner 'vins'";
const std::string kAlgo = "vins";

// The field names of a comma-separated key, spaces around them ignored.
std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> out;
  for (const std::string& part : split(s, ','))
    if (!trim(part).empty()) out.push_back(trim(part));
  return out;
}

std::string field_list(const std::vector<ObsField>& fields) {
  std::string s;
  for (const auto& f : fields) s += (s.empty() ? "" : ", ") + f.name;
  return s.empty() ? "(none)" : s;
}

// Ascending, unique observation coordinates of the named fields; `def` when
// the key is empty.
std::vector<uint32_t> coords_of(const std::string& key, const std::string& names,
                                const std::vector<ObsField>& fields,
                                const std::vector<uint32_t>& def) {
  const std::vector<std::string> list = split_names(names);
  if (list.empty()) return def;
  std::set<uint32_t> out;
  for (const auto& n : list) {
    const int f = find_field(fields, n);
    if (f < 0)
      fail(LFD_E_CONFIG, "%s: '%s' names field '%s', which the dataset does not have (fields: %s)",
           kOwner, key.c_str(), n.c_str(), field_list(fields).c_str());
    for (uint32_t j = 0; j < fields[f].size; ++j) out.insert(fields[f].offset + j);
  }
  return std::vector<uint32_t>(out.begin(), out.end());
}

std::vector<uint32_t> to_u32(const std::vector<int64_t>& v) {
  std::vector<uint32_t> out;
  for (int64_t x : v) out.push_back(static_cast<uint32_t>(x));
  return out;
}

}  // namespace

void vins_td_targets(const nn::Mlp& v_bar, const nn::Matrix& next_v, const float* rew,
                     const uint8_t* terminal, nn::Vector* out) {
  nn::Matrix vb;
  v_bar.infer_batch(next_v, vb);
  out->resize(next_v.cols());
  for (Eigen::Index i = 0; i < next_v.cols(); ++i)
    (*out)[i] = rew[i] + (terminal[i] ? 0.0f : vb(0, i));
}

void vins_ns_targets(const nn::Mlp& v_bar, const nn::Matrix& s_v, const nn::Matrix& s_tilde_v,
                     float lambda, nn::Vector* out) {
  nn::Matrix vb;
  v_bar.infer_batch(s_v, vb);
  out->resize(s_v.cols());
  for (Eigen::Index i = 0; i < s_v.cols(); ++i)
    (*out)[i] = vb(0, i) - lambda * (s_v.col(i) - s_tilde_v.col(i)).norm();
}

VinsLearner::VinsLearner(const Config& cfg) {
  ConfigReader r(cfg, kOwner);
  mu_ = r.get_double("mu", 1.0, 0.0, 1e6);
  lambda_ = r.get_double("ns_lambda", 10.0, 0.0, 1e6);
  rho_ = r.get_double("rho", 0.1, 0.0, 1e6);
  shoot_.k = static_cast<uint32_t>(r.get_int("k", 64, 1, 1 << 16));
  shoot_.alpha = static_cast<float>(r.get_double("alpha", 0.1, 0.0, 1e6));
  tau_ = r.get_double("tau", 0.005, 0.0, 1.0);
  batch_size_ = static_cast<uint32_t>(r.get_int("batch_size", 256, 1, 1 << 20));
  max_steps_ = static_cast<uint64_t>(r.get_int("steps", 2500, 0, int64_t{1} << 40));
  adam_opt_.lr = static_cast<float>(r.get_double("lr", 3e-4, 1e-8, 1.0));
  seed_ = static_cast<uint64_t>(r.get_int("seed", 0, 0, int64_t{1} << 52));
  shoot_.seed = seed_;
  shoot_.zero_base = r.get_choice("option", "bc", {"bc", "zero"}) == "zero";
  augment_ = r.get_bool("augment", true);
  normalize_ = r.get_bool("normalize", true);
  value_fields_ = r.get_string("value_fields", "");
  model_fields_ = r.get_string("model_fields", "");
  perturb_fields_ = r.get_string("perturb_fields", "");
  value_hidden_ = to_u32(r.get_int_list("value_hidden", {256}, 1, 8192));
  model_hidden_ = to_u32(r.get_int_list("model_hidden", {500, 500}, 1, 8192));
  // bc_<key> goes to the internal BcLearner as <key> (it validates them).
  bc_cfg_ = {{"hidden", "256,256,256"},
             {"activation", "relu"},
             {"loss", "mse"},
             {"seed", std::to_string(seed_)}};
  for (const auto& kv : cfg)
    if (kv.first.rfind("bc_", 0) == 0 && kv.first.size() > 3)
      bc_cfg_[kv.first.substr(3)] = r.get_string(kv.first, "");
  curve_opt_ = read_curve_options(r, /*only_if_given=*/true);
  r.finish();
  resolved_ = r.resolved();
  curve_ = CurveRecorder(curve_opt_, {"stage", "bc_train_loss", "bc_best_validation_loss",
                                      "td_loss", "ns_loss", "model_loss"});
  bc_ = std::make_unique<BcLearner>(bc_cfg_);
  rng_.seed_with(seed_);
}

void VinsLearner::add_demonstrations(const Dataset& ds) {
  if (!ds.action_space().is_discrete()) {
    Learner::add_demonstrations(ds);
  } else {
    fail(LFD_E_CONFIG, "%s needs box actions; the dataset holds %s", kOwner,
         ds.action_space().describe().c_str());
  }
  try {
    resolve_fields();
    bc_->add_demonstrations(ds);
  } catch (...) {
    demos_.pop_back();
    throw;
  }
}

void VinsLearner::resolve_fields() {
  const Dataset& first = demos_.front();
  const std::vector<ObsField>& fields = first.fields();
  std::vector<uint32_t> all(first.obs_dim());
  for (uint32_t i = 0; i < first.obs_dim(); ++i) all[i] = i;
  const std::vector<uint32_t> model = coords_of("model_fields", model_fields_, fields, all);
  const std::vector<uint32_t> value = coords_of("value_fields", value_fields_, fields, model);
  const std::vector<uint32_t> perturb = coords_of("perturb_fields", perturb_fields_, fields, value);
  auto subset = [](const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
    return std::includes(b.begin(), b.end(), a.begin(), a.end());
  };
  if (!subset(value, model))
    fail(LFD_E_CONFIG,
         "%s: value_fields '%s' must be a subset of model_fields '%s' (the value is evaluated "
         "on the model's prediction)",
         kOwner, value_fields_.c_str(), model_fields_.empty() ? "(all)" : model_fields_.c_str());
  if (!subset(perturb, value))
    fail(LFD_E_CONFIG,
         "%s: perturb_fields '%s' must be a subset of value_fields '%s' (only what the value "
         "sees can be perturbed)",
         kOwner, perturb_fields_.c_str(),
         value_fields_.empty() ? "(model_fields)" : value_fields_.c_str());
  shoot_.model_idx = model;
  value_idx_ = value;
  perturb_idx_ = perturb;
  shoot_.value_pos.clear();
  for (uint32_t c : value)
    shoot_.value_pos.push_back(
        static_cast<uint32_t>(std::lower_bound(model.begin(), model.end(), c) - model.begin()));
  perturb_in_value_.clear();
  for (uint32_t c : perturb)
    perturb_in_value_.push_back(
        static_cast<uint32_t>(std::lower_bound(value.begin(), value.end(), c) - value.begin()));
}

void VinsLearner::ensure_prepared() {
  if (prepared_) return;
  if (demos_.empty())
    fail(LFD_E_STATE, "%s has no demonstrations; call lfd_learner_add_demonstrations first",
         kOwner);
  resolve_fields();
  data_ = Transitions::from(demos_);
  if (data_.size() == 0) fail(LFD_E_STATE, "%s: the demonstrations hold no transition", kOwner);
  act_dim_ = data_.act_dim;
  const uint32_t dm = static_cast<uint32_t>(shoot_.model_idx.size());
  const uint32_t dv = static_cast<uint32_t>(value_idx_.size());
  // Per-coordinate mean and variance of the demonstration states (Sigma) and
  // of the model coordinates' changes.
  const double n = static_cast<double>(data_.obs.cols());
  auto moments = [&](uint32_t c, bool change, double* mean, double* var) {
    double s = 0, s2 = 0;
    for (Eigen::Index i = 0; i < data_.obs.cols(); ++i) {
      const double x = change ? data_.next_obs(c, i) - data_.obs(c, i) : data_.obs(c, i);
      s += x;
      s2 += x * x;
    }
    *mean = s / n;
    *var = std::max(0.0, s2 / n - *mean * *mean);
  };
  // 1/std, with coordinates that barely vary left unscaled.
  auto inv_std = [&](double var) {
    return normalize_ && var > 1e-12 ? static_cast<float>(1.0 / std::sqrt(var)) : 1.0f;
  };
  v_mean_.setZero(dv);
  v_inv_.setOnes(dv);
  m_mean_.setZero(dm);
  m_inv_.setOnes(dm);
  d_inv_.setOnes(dm);
  for (uint32_t j = 0; j < dm; ++j) {
    double mean, var;
    moments(shoot_.model_idx[j], false, &mean, &var);
    if (normalize_) m_mean_[j] = static_cast<float>(mean);
    m_inv_[j] = inv_std(var);
    moments(shoot_.model_idx[j], true, &mean, &var);
    d_inv_[j] = inv_std(var);
  }
  std::vector<double> v_var(dv);
  for (uint32_t j = 0; j < dv; ++j) {
    double mean;
    moments(value_idx_[j], false, &mean, &v_var[j]);
    if (normalize_) v_mean_[j] = static_cast<float>(mean);
    v_inv_[j] = inv_std(v_var[j]);
  }
  // s~ = s + N(0, rho Sigma), in the value's (normalized) input units; the
  // perturbed coordinates are value coordinates.
  perturb_std_.clear();
  for (uint32_t q : perturb_in_value_)
    perturb_std_.push_back(static_cast<float>(std::sqrt(rho_ * v_var[q])) * v_inv_[q]);
  rng_.seed_with(seed_ ^ 0x5649'4E53'0000'0001ull);
  nn::MlpSpec vs;
  vs.input_dim = dv;
  vs.hidden = value_hidden_;
  vs.output_dim = 1;
  vs.activation = Activation::kRelu;
  vs.layer_norm = true;
  v_ = nn::Mlp(vs, rng_);
  v_bar_ = v_;
  nn::MlpSpec ms;
  ms.input_dim = dm + act_dim_;
  ms.hidden = model_hidden_;
  ms.output_dim = dm;
  ms.activation = Activation::kRelu;
  ms.output_init_scale = 0.1f;
  m_ = nn::Mlp(ms, rng_);
  adam_v_ = nn::Adam(v_.num_params(), adam_opt_);
  adam_m_ = nn::Adam(m_.num_params(), adam_opt_);
  acting_at_ = UINT64_MAX;
  prepared_ = true;
}

void VinsLearner::refresh_acting() const {
  if (acting_at_ == steps_) return;
  if (!prepared_) fail(LFD_E_STATE, "%s has not been trained yet", kOwner);
  // Raw-unit copies: value(x) = v((x - mean) inv); model(x, a) = change,
  // the network's output divided by d_inv.
  const Eigen::Index dm = m_mean_.size(), m = act_dim_;
  act_v_ = nn::fold_affine(v_, v_inv_, -v_mean_.cwiseProduct(v_inv_), nn::Vector(), nn::Vector());
  nn::Vector in_scale = nn::Vector::Ones(dm + m), in_shift = nn::Vector::Zero(dm + m);
  in_scale.head(dm) = m_inv_;
  in_shift.head(dm) = -m_mean_.cwiseProduct(m_inv_);
  act_m_ = nn::fold_affine(m_, in_scale, in_shift, d_inv_.cwiseInverse(), nn::Vector::Zero(dm));
  for (int zero = 0; zero < 2; ++zero) {
    act_params_[zero] = shoot_;
    act_params_[zero].zero_base = zero != 0;
  }
  acting_at_ = steps_;
}

const nn::Mlp& VinsLearner::acting_value() const {
  refresh_acting();
  return act_v_;
}

const nn::Mlp& VinsLearner::acting_model() const {
  refresh_acting();
  return act_m_;
}

void VinsLearner::append_transitions(const Transitions& t) {
  if (!prepared_)
    fail(LFD_E_STATE, "%s: append_transitions needs the prepared learner (ensure_prepared)",
         kOwner);
  if (t.obs_dim != data_.obs_dim || t.act_dim != data_.act_dim)
    fail(LFD_E_DIMENSION, "%s: transitions of %u/%u obs/action dims, the buffer holds %u/%u",
         kOwner, t.obs_dim, t.act_dim, data_.obs_dim, data_.act_dim);
  data_.append(t);
}

void VinsLearner::train_value_model(uint64_t n, bool negative_sampling) {
  ensure_prepared();
  for (uint64_t i = 0; i < n; ++i) step(negative_sampling ? static_cast<float>(mu_) : 0.0f);
}

void VinsLearner::act(const float* obs, float* act, bool zero_base, Rng* rng) const {
  refresh_acting();
  if (!bc_policy_) bc_policy_ = std::make_unique<Policy>(bc_->export_policy());
  thread_local std::vector<float> base;
  base.assign(act_dim_, 0.0f);
  if (!zero_base) bc_policy_->act(obs, base.data());
  vins_shoot(act_params_[zero_base ? 1 : 0], act_v_, act_m_, bc_policy_->snapshot().act_space,
             obs, data_.obs_dim, base.data(), act, rng);
}

nn::Vector VinsLearner::value_of(const nn::Matrix& obs) const {
  if (!prepared_) fail(LFD_E_STATE, "%s has not been trained yet", kOwner);
  nn::Matrix x(static_cast<Eigen::Index>(value_idx_.size()), obs.cols()), y;
  for (Eigen::Index i = 0; i < obs.cols(); ++i)
    for (size_t j = 0; j < value_idx_.size(); ++j) {
      const Eigen::Index q = static_cast<Eigen::Index>(j);
      x(q, i) = (obs(value_idx_[j], i) - v_mean_[q]) * v_inv_[q];
    }
  v_.infer_batch(x, y);
  return y.row(0).transpose();
}

void VinsLearner::step(float mu) {
  const Eigen::Index b = batch_size_;
  const Eigen::Index dv = static_cast<Eigen::Index>(value_idx_.size());
  const Eigen::Index dm = static_cast<Eigen::Index>(shoot_.model_idx.size());
  const Eigen::Index ntd = augment_ ? 2 * b : b;
  idx_.resize(b);
  for (auto& i : idx_) i = static_cast<uint32_t>(rng_.uniform_int(data_.size()));

  // Value inputs: [TD states (originals, then interpolated) | negative samples].
  xv_.resize(dv, ntd + b);
  next_v_.resize(dv, ntd);
  sv_.resize(dv, b);
  rew_.resize(ntd);
  term_.resize(ntd);
  for (Eigen::Index i = 0; i < b; ++i) {
    const uint32_t t = idx_[i];
    for (Eigen::Index j = 0; j < dv; ++j) {
      xv_(j, i) = (data_.obs(value_idx_[j], t) - v_mean_[j]) * v_inv_[j];
      next_v_(j, i) = (data_.next_obs(value_idx_[j], t) - v_mean_[j]) * v_inv_[j];
    }
    rew_[i] = data_.rew[t];
    term_[i] = data_.terminal[t];
    if (augment_) {
      // (s + u (s' - s), a, u r, s'), u ~ U[0, 1].
      const float u = static_cast<float>(rng_.uniform());
      xv_.col(b + i) = xv_.col(i) + u * (next_v_.col(i) - xv_.col(i));
      next_v_.col(b + i) = next_v_.col(i);
      rew_[b + i] = u * rew_[i];
      term_[b + i] = term_[i];
    }
    // s~ = s + N(0, rho Sigma) on the perturbed coordinates.
    sv_.col(i) = xv_.col(i);
    xv_.col(ntd + i) = xv_.col(i);
    for (size_t q = 0; q < perturb_in_value_.size(); ++q)
      xv_(perturb_in_value_[q], ntd + i) += perturb_std_[q] * static_cast<float>(rng_.normal());
  }
  vins_td_targets(v_bar_, next_v_, rew_.data(), term_.data(), &y_td_);
  stv_ = xv_.rightCols(b);
  vins_ns_targets(v_bar_, sv_, stv_, static_cast<float>(lambda_), &y_ns_);

  // L = L_td + mu L_ns, both mean squared errors.
  const nn::Matrix& v = v_.forward(xv_);
  gv_.resize(1, ntd + b);
  double ltd = 0, lns = 0;
  for (Eigen::Index i = 0; i < ntd; ++i) {
    const float e = v(0, i) - y_td_[i];
    ltd += static_cast<double>(e) * e;
    gv_(0, i) = 2.0f * e / static_cast<float>(ntd);
  }
  for (Eigen::Index i = 0; i < b; ++i) {
    const float e = v(0, ntd + i) - y_ns_[i];
    lns += static_cast<double>(e) * e;
    gv_(0, ntd + i) = mu * 2.0f * e / static_cast<float>(b);
  }
  td_loss_ = ltd / static_cast<double>(ntd);
  ns_loss_ = lns / static_cast<double>(b);
  if (!std::isfinite(td_loss_) || !std::isfinite(ns_loss_))
    fail(LFD_E_NUMERIC, "%s: value loss became %g (td) / %g (ns) at step %llu; try a lower 'lr'",
         kOwner, td_loss_, ns_loss_, static_cast<unsigned long long>(steps_));
  v_.zero_grad();
  v_.backward(gv_);
  adam_v_.step(v_.params(), v_.grads());

  // Model: predicts s'_m - s_m from (s_m, a); loss mean ||M(s, a) - s'||_2.
  xm_.resize(dm + act_dim_, b);
  tm_.resize(dm, b);
  for (Eigen::Index i = 0; i < b; ++i) {
    const uint32_t t = idx_[i];
    for (Eigen::Index j = 0; j < dm; ++j) {
      const uint32_t c = shoot_.model_idx[j];
      xm_(j, i) = (data_.obs(c, t) - m_mean_[j]) * m_inv_[j];
      tm_(j, i) = (data_.next_obs(c, t) - data_.obs(c, t)) * d_inv_[j];
    }
    for (uint32_t d = 0; d < act_dim_; ++d) xm_(dm + d, i) = data_.act(d, t);
  }
  const nn::Matrix& pm = m_.forward(xm_);
  model_loss_ = nn::l2_norm_loss(pm, tm_, nullptr, &gm_);
  if (!std::isfinite(model_loss_))
    fail(LFD_E_NUMERIC, "%s: model loss became %g at step %llu; try a lower 'lr'", kOwner,
         model_loss_, static_cast<unsigned long long>(steps_));
  m_.zero_grad();
  m_.backward(gm_);
  adam_m_.step(m_.params(), m_.grads());

  // phi_bar <- phi_bar + tau (phi - phi_bar).
  const float tau = static_cast<float>(tau_);
  v_bar_.params() += tau * (v_.params() - v_bar_.params());
  ++steps_;
}

TrainReport VinsLearner::iterate(uint64_t budget_left, ProgressReporter& progress) {
  if (demos_.empty())
    fail(LFD_E_STATE, "%s has no demonstrations; call lfd_learner_add_demonstrations first",
         kOwner);
  started_ = true;
  TrainReport report;
  const CurveClock clock(curve_);
  if (!bc_->finished()) {
    // Stage 1: the BC policy (one epoch of the bc learner).
    progress.set_stage("bc");
    const uint64_t epochs_before = bc_->epochs();
    report = bc_->iterate(budget_left, progress);
    if (curve_.enabled() && (bc_->epochs() > epochs_before || bc_->finished())) {
      CurveRow row;
      row.steps = steps_done();
      row.values = {1.0, bc_->last_train_loss(), bc_->best_validation_loss(), NAN, NAN, NAN};
      curve_.record(env_, row, [this] { return bc_->export_policy(); });
    }
  } else {
    ensure_prepared();
    progress.set_stage("value and model");
    progress.set_names("value loss", "model loss");  // value: td + mu * negative sampling
    const uint64_t chunk = 1000;
    uint64_t n = std::min<uint64_t>(chunk, max_steps_ - steps_);
    if (budget_left > 0) n = std::min(n, budget_left);
    for (uint64_t i = 0; i < n; ++i) {
      step(static_cast<float>(mu_));
      progress.report(steps_done(), td_loss_ + mu_ * ns_loss_, model_loss_);
    }
    ++iteration_;
    report.loss = td_loss_ + mu_ * ns_loss_;
    report.validation_loss = model_loss_;
    if (curve_.enabled()) {
      CurveRow row;
      row.steps = steps_done();
      row.values = {2.0, NAN, NAN, td_loss_, ns_loss_, model_loss_};
      curve_.record(env_, row, [this] { return export_policy(); });
    }
  }
  report.finished = finished();
  report.iteration = iteration_;
  report.steps = steps_done();
  report.elapsed_seconds = progress.elapsed();
  return report;
}

PolicySnapshot VinsLearner::export_policy() const {
  if (!prepared_ || steps_ == 0)
    fail(LFD_E_STATE, "%s has not been trained yet; call lfd_learner_train first", kOwner);
  PolicySnapshot s = bc_->export_policy();  // "pi" with its normalizer
  s.algorithm = kAlgo;
  s.networks.push_back(acting_value().to_data("value"));
  s.networks.push_back(acting_model().to_data("model"));
  s.act_kind = LFD_ACT_PROCEDURE;
  s.procedure = kVinsShootProcedure;
  s.procedure_params.clear();
  shoot_.to_params(&s.procedure_params);
  s.metadata["bc_config"] = s.metadata["config"];
  s.metadata["config"] = config_to_text(resolved_);
  s.metadata["train_steps"] = std::to_string(steps_done());
  s.metadata["bc_train_steps"] = std::to_string(bc_->steps_done());
  return s;
}

void VinsLearner::describe_state(StateArchive& ar) {
  ar.datasets(demos_);
  describe_nested(*bc_, "bc.", ar);  // its entries prefixed "bc."
  if (curve_.enabled()) ar.nested("curve.", [&](StateArchive& a) { curve_.describe(a); });
  ar.item("prepared", prepared_);
  if (ar.loading()) {
    started_ = bc_->steps_done() > 0;
    if (demos_.empty()) {
      if (prepared_) ar.reject("is prepared but holds no demonstrations");
      return;
    }
    resolve_fields();
  }
  if (!prepared_) return;
  if (ar.loading()) {
    started_ = true;
    prepared_ = false;
    ensure_prepared();  // data, statistics and the networks' shapes
  }
  ar.network("value", v_);
  ar.network("value_target", v_bar_);
  ar.network("model", m_);
  uint64_t tv = adam_v_.t(), tm = adam_m_.t();
  ar.pack("counters", steps_, iteration_, tv, tm);
  ar.adam("adam_value", adam_v_, tv);
  ar.adam("adam_model", adam_m_, tm);
  ar.rng("rng", rng_);
  ar.item("td_loss", td_loss_);
  ar.item("ns_loss", ns_loss_);
  ar.item("model_loss", model_loss_);
  if (ar.loading()) {
    acting_at_ = UINT64_MAX;
    bc_policy_.reset();
  }
}

}  // namespace lfd
