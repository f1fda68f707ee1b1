#include "nn/losses.h"

#include <cmath>

#include "core/error.h"

namespace lfd::nn {

RowVector sample_scale(const Vector* w, Eigen::Index batch, const char* what) {
  if (batch <= 0) fail(LFD_E_DIMENSION, "%s: the batch is empty, expected >= 1 sample", what);
  if (!w) return RowVector::Constant(batch, 1.0f / static_cast<float>(batch));
  if (w->size() != batch)
    fail(LFD_E_DIMENSION, "%s: %ld sample weights for a batch of %ld", what,
         static_cast<long>(w->size()), static_cast<long>(batch));
  double sum = 0.0;
  for (Eigen::Index i = 0; i < batch; ++i) {
    const float wi = (*w)(i);
    if (!std::isfinite(wi) || wi < 0.0f)
      fail(LFD_E_INVALID_ARGUMENT, "%s: sample weight %ld is %g, expected finite and >= 0",
           what, static_cast<long>(i), static_cast<double>(wi));
    sum += wi;
  }
  if (!(sum > 0.0))
    fail(LFD_E_INVALID_ARGUMENT, "%s: the sample weights sum to 0, expected > 0", what);
  return (w->transpose() * static_cast<float>(1.0 / sum)).eval();
}

float mse_loss(const Matrix& pred, const Matrix& target, const Vector* w, Matrix* grad) {
  if (pred.rows() != target.rows() || pred.cols() != target.cols())
    fail(LFD_E_DIMENSION, "mse_loss: prediction is %ldx%ld but target is %ldx%ld",
         static_cast<long>(pred.rows()), static_cast<long>(pred.cols()),
         static_cast<long>(target.rows()), static_cast<long>(target.cols()));
  if (pred.rows() == 0) fail(LFD_E_DIMENSION, "mse_loss: prediction has 0 rows");
  const float inv_d = 1.0f / static_cast<float>(pred.rows());
  if (!w) {
    // Uniform weights: one pass, no per-sample row.
    const float scale = inv_d / static_cast<float>(pred.cols());
    if (grad) {
      grad->resize(pred.rows(), pred.cols());
      grad->array() = pred.array() - target.array();
      const float loss = grad->squaredNorm() * scale;
      *grad *= 2.0f * scale;
      return loss;
    }
    return (pred - target).squaredNorm() * scale;
  }
  const RowVector s = sample_scale(w, pred.cols(), "mse_loss");
  const Matrix diff = pred - target;
  const float loss = (diff.colwise().squaredNorm().cwiseProduct(s)).sum() * inv_d;
  if (grad) *grad = (diff.array().rowwise() * (s.array() * (2.0f * inv_d))).matrix();
  return loss;
}

float l2_norm_loss(const Matrix& pred, const Matrix& target, const Vector* w, Matrix* grad) {
  if (pred.rows() != target.rows() || pred.cols() != target.cols())
    fail(LFD_E_DIMENSION, "l2_norm_loss: prediction is %ldx%ld but target is %ldx%ld",
         static_cast<long>(pred.rows()), static_cast<long>(pred.cols()),
         static_cast<long>(target.rows()), static_cast<long>(target.cols()));
  if (pred.rows() == 0) fail(LFD_E_DIMENSION, "l2_norm_loss: prediction has 0 rows");
  const RowVector s = sample_scale(w, pred.cols(), "l2_norm_loss");
  if (grad) grad->resize(pred.rows(), pred.cols());
  double loss = 0.0;
  for (Eigen::Index i = 0; i < pred.cols(); ++i) {
    const float n = (pred.col(i) - target.col(i)).norm();
    loss += static_cast<double>(s[i]) * n;
    if (grad) {
      if (n > 0.0f)
        grad->col(i) = (pred.col(i) - target.col(i)) * (s[i] / n);
      else
        grad->col(i).setZero();
    }
  }
  return static_cast<float>(loss);
}

}  // namespace lfd::nn
