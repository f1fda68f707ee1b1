#include "learners/reference_reward.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"

namespace lfd {
namespace {

float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

}  // namespace

ReferenceRewardOptions read_reference_reward_options(ConfigReader& r) {
  ReferenceRewardOptions o;
  o.hidden.clear();
  for (int64_t h : r.get_int_list("reward_hidden", {256}, 1, 8192))
    o.hidden.push_back(static_cast<uint32_t>(h));
  o.lr = static_cast<float>(r.get_double("reward_lr", 5e-3, 1e-8, 1.0));
  o.steps = static_cast<uint64_t>(r.get_int("reward_steps", 10000, 0, int64_t{1} << 40));
  o.segments = static_cast<uint32_t>(r.get_int("reward_segments", 32, 1, 1 << 16));
  o.segment_length = static_cast<uint32_t>(r.get_int("reward_segment_length", 50, 1, 1 << 16));
  o.state_noise = static_cast<float>(r.get_double("reward_state_noise", 0.1, 0.0, 10.0));
  o.action_noise = static_cast<float>(r.get_double("reward_action_noise", 0.1, 0.0, 10.0));
  o.bradley_terry =
      r.get_choice("reward_loss", "exp_margin", {"exp_margin", "bradley_terry"}) == "bradley_terry";
  o.smooth_coef = static_cast<float>(r.get_double("reward_smooth_coef", 1.0, 0.0, 1e6));
  return o;
}

ReferenceReward::ReferenceReward(const ReferenceRewardOptions& o, const RankedTransitions& data,
                                 Rng& rng)
    : opt_(o), data_(data) {
  const Transitions& t = *data.data;
  // Episode lengths, and the windows: L consecutive steps of one episode.
  std::map<uint32_t, uint32_t> length_of;
  for (uint32_t e : t.episode) ++length_of[e];
  uint32_t shortest = UINT32_MAX;
  for (size_t r = 0; r < data.levels->num_levels(); ++r)
    for (uint32_t c : data.levels->members(r)) shortest = std::min(shortest, length_of[t.episode[c]]);
  length_ = std::min(opt_.segment_length, shortest);
  starts_.resize(data.levels->num_levels());
  for (size_t r = 0; r < starts_.size(); ++r) {
    for (uint32_t c : data.levels->members(r)) {
      const size_t last = static_cast<size_t>(c) + length_ - 1;
      if (last < t.size() && t.episode[last] == t.episode[c] && t.step[last] == t.step[c] + length_ - 1)
        starts_[r].push_back(c);
    }
    if (starts_[r].empty())
      fail(LFD_E_STATE, "reference reward: quality rank %zu has no segment of %u steps", r, length_);
  }
  nn::MlpSpec s;
  s.input_dim = t.obs_dim + t.act_dim;
  s.hidden = opt_.hidden;
  s.activation = Activation::kRelu;
  s.output_dim = 1;
  net_ = nn::Mlp(s, rng);
  nn::Adam::Options ao;
  ao.lr = opt_.lr;
  adam_ = nn::Adam(net_.num_params(), ao);
}

void ReferenceReward::draw(Rng& rng) {
  const Transitions& t = *data_.data;
  const uint32_t od = t.obs_dim, ad = t.act_dim;
  const size_t n = starts_.size() * opt_.segments;
  x_.resize(od + ad, static_cast<Eigen::Index>(n * length_));
  Eigen::Index col = 0;
  for (size_t r = 0; r < starts_.size(); ++r)
    for (uint32_t k = 0; k < opt_.segments; ++k) {
      const uint32_t c0 = starts_[r][rng.uniform_int(starts_[r].size())];
      for (uint32_t s = 0; s < length_; ++s, ++col) {
        const uint32_t c = c0 + s;
        for (uint32_t i = 0; i < od; ++i) {
          const float v = t.obs(i, c);
          x_(i, col) = v + opt_.state_noise * v * static_cast<float>(rng.normal());
        }
        for (uint32_t i = 0; i < ad; ++i)
          x_(od + i, col) = t.act(i, c) + opt_.action_noise * static_cast<float>(rng.normal());
      }
    }
}

double ReferenceReward::step(Rng& rng) {
  draw(rng);
  const nn::Matrix& out = net_.forward(x_);
  const Eigen::Index m = static_cast<Eigen::Index>(starts_.size() * opt_.segments);
  const Eigen::Index len = length_;
  const int levels = static_cast<int>(starts_.size());
  nn::RowVector r(out.cols()), dr = nn::RowVector::Zero(out.cols());
  for (Eigen::Index j = 0; j < out.cols(); ++j) r[j] = 2.0f * (0.1f + sigmoid(out(0, j)));
  // Segment returns and goodness (N-1 for rank 0, the best).
  std::vector<double> R(static_cast<size_t>(m)), dR(static_cast<size_t>(m), 0.0);
  std::vector<int> good(static_cast<size_t>(m));
  for (Eigen::Index i = 0; i < m; ++i) {
    const double sum = static_cast<double>(r.segment(i * len, len).sum());
    R[static_cast<size_t>(i)] = opt_.bradley_terry ? sum : sum / static_cast<double>(len);
    good[static_cast<size_t>(i)] = levels - 1 - static_cast<int>(i / opt_.segments);
  }
  double global = 0;
  if (opt_.bradley_terry) {
    size_t pairs = 0;
    for (size_t i = 0; i < R.size(); ++i)
      for (size_t j = 0; j < R.size(); ++j)
        if (good[i] > good[j]) {
          const double d = R[i] - R[j];
          global += std::log1p(std::exp(-std::fabs(d))) + std::max(-d, 0.0);  // -log sigmoid(d)
          const double g = -1.0 / (1.0 + std::exp(d));                        // d/dd
          dR[i] += g;
          dR[j] -= g;
          ++pairs;
        }
    if (pairs) {
      global /= static_cast<double>(pairs);
      for (double& v : dR) v /= static_cast<double>(pairs);
    }
  } else {
    const double pairs = static_cast<double>(R.size() * R.size());
    for (size_t i = 0; i < R.size(); ++i)
      for (size_t j = 0; j < R.size(); ++j) {
        const double margin = std::exp(std::max(good[i] - good[j], 0));
        const double e = std::exp(-(R[i] - R[j]) * margin);
        global += e;
        dR[i] -= margin * e / pairs;
        dR[j] += margin * e / pairs;
      }
    global /= pairs;
  }
  // Within-segment smoothness: mean over t, t' of (r_t - r_t')^2 = 2 var.
  double local = 0;
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto seg = r.segment(i * len, len);
    const double mean = static_cast<double>(seg.sum()) / static_cast<double>(len);
    double var = 0;
    for (Eigen::Index s = 0; s < len; ++s) var += (seg[s] - mean) * (seg[s] - mean);
    var /= static_cast<double>(len);
    local += 2.0 * var;
    for (Eigen::Index s = 0; s < len; ++s)
      dr[i * len + s] += static_cast<float>(opt_.smooth_coef * 4.0 * (seg[s] - mean) /
                                            (static_cast<double>(len) * static_cast<double>(m)));
    const double per_step = opt_.bradley_terry ? 1.0 : 1.0 / static_cast<double>(len);
    for (Eigen::Index s = 0; s < len; ++s)
      dr[i * len + s] += static_cast<float>(dR[static_cast<size_t>(i)] * per_step);
  }
  local /= static_cast<double>(m);
  const double loss = global + opt_.smooth_coef * local;
  if (!std::isfinite(loss))
    fail(LFD_E_NUMERIC, "reference reward: loss became %g at step %llu; try a lower 'reward_lr'",
         loss, static_cast<unsigned long long>(steps_));
  grad_.resize(1, out.cols());
  for (Eigen::Index j = 0; j < out.cols(); ++j) {
    const float sg = sigmoid(out(0, j));
    grad_(0, j) = dr[j] * 2.0f * sg * (1.0f - sg);
  }
  net_.zero_grad();
  net_.backward(grad_);
  adam_.step(net_.params(), net_.grads());
  ++steps_;
  return loss;
}

void ReferenceReward::reward(const nn::Matrix& sa, nn::RowVector* out) const {
  nn::Matrix y;
  net_.infer_batch(sa, y);
  out->resize(y.cols());
  for (Eigen::Index j = 0; j < y.cols(); ++j) (*out)[j] = 2.0f * (0.1f + sigmoid(y(0, j)));
}

nn::RowVector ReferenceReward::reward_of_data() const {
  const Transitions& t = *data_.data;
  nn::Matrix sa(t.obs_dim + t.act_dim, static_cast<Eigen::Index>(t.size()));
  sa.topRows(t.obs_dim) = t.obs;
  sa.bottomRows(t.act_dim) = t.act;
  nn::RowVector r;
  reward(sa, &r);
  return r;
}

std::vector<double> ReferenceReward::level_means() const {
  const nn::RowVector r = reward_of_data();
  std::vector<double> means;
  for (size_t k = 0; k < data_.levels->num_levels(); ++k) {
    double s = 0;
    for (uint32_t c : data_.levels->members(k)) s += r[c];
    means.push_back(s / static_cast<double>(data_.levels->level_size(k)));
  }
  return means;
}

std::vector<double> ReferenceReward::normalized(const std::vector<double>& means) {
  double total = 0;
  for (double m : means) total += m;
  std::vector<double> w;
  for (double m : means) w.push_back(total > 0 ? m / total : 1.0 / static_cast<double>(means.size()));
  return w;
}

void ReferenceReward::describe(StateArchive& ar, const std::string& prefix) {
  ar.network(prefix + "net", net_);
  ar.adam(prefix + "adam", adam_);
  ar.item(prefix + "steps", steps_);
}

}  // namespace lfd
