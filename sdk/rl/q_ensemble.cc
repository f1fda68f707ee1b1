#include "rl/q_ensemble.h"

#include <cmath>

#include "core/error.h"

namespace lfd::rl {

QEnsemble::QEnsemble(const QEnsembleSpec& spec, Rng& rng) {
  if (spec.heads == 0) fail(LFD_E_INVALID_ARGUMENT, "Q ensemble: heads must be >= 1");
  nn::MlpSpec ms;
  ms.input_dim = spec.obs_dim + spec.act_dim;
  ms.hidden = spec.hidden;
  ms.activation = spec.activation;
  ms.output_dim = 1;
  for (uint32_t k = 0; k < spec.heads; ++k) {
    heads_.emplace_back(ms, rng);
    targets_.push_back(heads_.back());
  }
}

void QEnsemble::target_min(const nn::Matrix& sa, nn::RowVector* out) const {
  nn::Matrix y;
  for (size_t k = 0; k < targets_.size(); ++k) {
    targets_[k].infer_batch(sa, y);
    if (k == 0)
      *out = y.row(0);
    else
      *out = out->cwiseMin(y.row(0));
  }
}

void QEnsemble::online_min(const nn::Matrix& sa, nn::RowVector* out) const {
  nn::Matrix y;
  for (size_t k = 0; k < heads_.size(); ++k) {
    heads_[k].infer_batch(sa, y);
    if (k == 0)
      *out = y.row(0);
    else
      *out = out->cwiseMin(y.row(0));
  }
}

void QEnsemble::polyak(float tau) {
  for (size_t k = 0; k < heads_.size(); ++k)
    targets_[k].params() += tau * (heads_[k].params() - targets_[k].params());
}

void QEnsemble::describe(StateArchive& ar, const std::string& prefix) {
  for (size_t k = 0; k < heads_.size(); ++k) {
    ar.network(prefix + "q" + std::to_string(k), heads_[k]);
    ar.network(prefix + "q" + std::to_string(k) + "_target", targets_[k]);
  }
}

void stack_rows(const nn::Matrix& top, const nn::Matrix& bottom, nn::Matrix* out) {
  if (top.cols() != bottom.cols())
    fail(LFD_E_DIMENSION, "stack_rows: %ld and %ld columns", static_cast<long>(top.cols()),
         static_cast<long>(bottom.cols()));
  out->resize(top.rows() + bottom.rows(), top.cols());
  out->topRows(top.rows()) = top;
  out->bottomRows(bottom.rows()) = bottom;
}

double cql_logsumexp(const nn::Matrix& entries, float temperature, nn::Matrix* dentries) {
  if (!(temperature > 0.0f)) fail(LFD_E_INVALID_ARGUMENT, "cql_logsumexp: temperature %g", temperature);
  const Eigen::Index m = entries.rows(), b = entries.cols();
  if (m == 0 || b == 0) fail(LFD_E_DIMENSION, "cql_logsumexp: no entries");
  if (dentries) dentries->resize(m, b);
  double total = 0;
  for (Eigen::Index j = 0; j < b; ++j) {
    const auto col = entries.col(j).array() / temperature;
    const float mx = col.maxCoeff();
    const Eigen::ArrayXf e = (col - mx).exp();
    const double sum = static_cast<double>(e.sum());
    total += temperature * (static_cast<double>(mx) + std::log(sum));
    if (dentries) dentries->col(j) = (e / static_cast<float>(sum * static_cast<double>(b))).matrix();
  }
  return total / static_cast<double>(b);
}

}  // namespace lfd::rl
