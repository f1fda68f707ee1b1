#include "rl/critic_fit.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/error.h"
#include "nn/lbfgs.h"

namespace lfd::rl {

namespace {

void check_shapes(const nn::Mlp& vf, const nn::Matrix& obs, const nn::RowVector& targets) {
  if (vf.empty() || vf.output_dim() != 1)
    fail(LFD_E_DIMENSION, "critic fit: the value network must have 1 output, it has %u",
         vf.output_dim());
  if (obs.rows() != static_cast<Eigen::Index>(vf.input_dim()) || obs.cols() == 0 ||
      targets.size() != obs.cols())
    fail(LFD_E_DIMENSION, "critic fit: observations are %lldx%lld and targets %lld for a value "
         "network of input %u; expected input_dim rows, >= 1 column and one target per column",
         static_cast<long long>(obs.rows()), static_cast<long long>(obs.cols()),
         static_cast<long long>(targets.size()), vf.input_dim());
}

double weight_penalty(const nn::Mlp& vf) {
  double s = 0;
  for (size_t k = 0; k < vf.num_layers(); ++k)
    s += static_cast<double>(vf.weight(k).squaredNorm());
  return s;
}

}  // namespace

double critic_loss(nn::Mlp& vf, const nn::Matrix& obs, const nn::RowVector& targets, float l2,
                   nn::Vector* grad, double* mse) {
  check_shapes(vf, obs, targets);
  if (!(l2 >= 0.0f) || !std::isfinite(l2))
    fail(LFD_E_INVALID_ARGUMENT, "critic fit: l2 is %g; expected a finite value >= 0",
         static_cast<double>(l2));
  const nn::Matrix& out = vf.forward(obs);
  const nn::RowVector diff = out.row(0) - targets;
  const double n = static_cast<double>(diff.size());
  const double m = diff.cast<double>().squaredNorm() / n;
  if (mse) *mse = m;
  const double loss = m + static_cast<double>(l2) * weight_penalty(vf);
  if (grad) {
    const nn::Matrix dout = diff * static_cast<float>(2.0 / n);
    vf.zero_grad();
    vf.backward(dout);
    *grad = vf.grads();
    if (l2 > 0) {
      for (const auto& layer : vf.layers()) {
        const Eigen::Index off = static_cast<Eigen::Index>(layer.w);
        const Eigen::Index cnt = static_cast<Eigen::Index>(layer.in) * layer.out;
        grad->segment(off, cnt) += (2.0f * l2) * vf.params().segment(off, cnt);
      }
    }
  }
  return loss;
}

CriticFitStats fit_critic(nn::Mlp& vf, const nn::Matrix& obs, const nn::RowVector& targets,
                          const CriticFitOptions& o, nn::Adam* adam, Rng* rng,
                          const Collective* coll) {
  check_shapes(vf, obs, targets);
  // The loss (and gradient, and MSE) of this rank's batch, or their mean
  // over the ranks.
  const bool dist = coll != nullptr && coll->distributed();
  const auto loss_of = [&](const nn::Matrix& x, const nn::RowVector& t, nn::Vector* g,
                           double* mse) {
    double l = critic_loss(vf, x, t, o.l2, g, mse);
    if (!dist) return l;
    double s[2] = {l, mse ? *mse : 0.0};
    coll->mean(g ? g->data() : nullptr, g ? static_cast<size_t>(g->size()) : 0, s, 2,
               "critic loss and gradient");
    if (mse) *mse = s[1];
    return s[0];
  };
  if (o.method == CriticMethod::kLbfgs && (o.lbfgs_iters < 1 || o.lbfgs_history < 1))
    fail(LFD_E_INVALID_ARGUMENT, "critic fit: lbfgs_iters (%d) and lbfgs_history (%d) must be "
         ">= 1", o.lbfgs_iters, o.lbfgs_history);
  if (o.method == CriticMethod::kAdam) {
    if (o.epochs < 1 || o.minibatch < 1 || !(o.lr > 0.0f) || !std::isfinite(o.lr))
      fail(LFD_E_INVALID_ARGUMENT, "critic fit: epochs (%u), minibatch (%u) and lr (%g) must be "
           "> 0", o.epochs, o.minibatch, static_cast<double>(o.lr));
    if (adam == nullptr || rng == nullptr || adam->size() != vf.num_params())
      fail(LFD_E_INVALID_ARGUMENT, "critic fit: the adam method needs an Adam over the value "
           "network's %zu parameters and an Rng", vf.num_params());
  }
  CriticFitStats st;
  const nn::Vector start = vf.params();
  st.loss_before = loss_of(obs, targets, nullptr, nullptr);
  if (!std::isfinite(st.loss_before))
    fail(LFD_E_NUMERIC, "critic fit: the value loss before fitting is not finite (%g)",
         st.loss_before);
  try {
    if (o.method == CriticMethod::kLbfgs) {
      nn::LbfgsOptions lo;
      lo.max_iter = o.lbfgs_iters;
      lo.history = o.lbfgs_history;
      nn::Vector x = start;
      const nn::LbfgsResult r = nn::lbfgs_minimize(
          [&](const nn::Vector& p, nn::Vector* g) {
            vf.params() = p;
            return loss_of(obs, targets, g, nullptr);
          },
          &x, lo);
      vf.params() = x;
      st.iterations = r.iterations;
      st.evaluations = r.evaluations;
    } else {
      adam->set_lr(o.lr);
      const Eigen::Index n = obs.cols();
      const Eigen::Index mb = std::min<Eigen::Index>(o.minibatch, n);
      std::vector<uint32_t> perm(static_cast<size_t>(n));
      nn::Matrix x;
      nn::RowVector t;
      nn::Vector g;
      for (uint32_t e = 0; e < o.epochs; ++e) {
        std::iota(perm.begin(), perm.end(), 0u);
        rng->shuffle(perm);
        for (Eigen::Index b0 = 0; b0 < n; b0 += mb) {
          const Eigen::Index cnt = std::min(mb, n - b0);
          x.resize(obs.rows(), cnt);
          t.resize(cnt);
          for (Eigen::Index j = 0; j < cnt; ++j) {
            x.col(j) = obs.col(perm[static_cast<size_t>(b0 + j)]);
            t[j] = targets[perm[static_cast<size_t>(b0 + j)]];
          }
          const double l = loss_of(x, t, &g, nullptr);
          if (!std::isfinite(l))
            fail(LFD_E_NUMERIC, "critic fit: the minibatch value loss is not finite (%g)", l);
          adam->step(vf.params(), g);
          ++st.iterations;
          ++st.evaluations;
        }
      }
    }
    st.loss_after = loss_of(obs, targets, nullptr, &st.mse_after);
    if (!std::isfinite(st.loss_after))
      fail(LFD_E_NUMERIC, "critic fit: the value loss after fitting is not finite (%g)",
           st.loss_after);
  } catch (...) {
    vf.params() = start;
    throw;
  }
  return st;
}

CriticFitStats fit_critic(ActorCritic& ac, const RolloutBuffer& buf, const CriticFitOptions& o,
                          nn::Adam* adam, Rng* rng, const Collective* coll) {
  if (buf.ret.size() != buf.size() || static_cast<size_t>(buf.obs.cols()) != buf.size())
    fail(LFD_E_DIMENSION, "critic fit: the rollout buffer has %zu returns and %lld observations "
         "for %zu steps; call compute_advantages first", buf.ret.size(),
         static_cast<long long>(buf.obs.cols()), buf.size());
  const nn::RowVector targets =
      Eigen::Map<const nn::RowVector>(buf.ret.data(), static_cast<Eigen::Index>(buf.ret.size()));
  return fit_critic(ac.vf(), buf.obs, targets, o, adam, rng, coll);
}

}  // namespace lfd::rl
