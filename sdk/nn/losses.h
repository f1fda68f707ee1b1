// Regression loss and the per-sample weighting shared by every loss of
// lfd::nn. Every loss returns the weighted MEAN over the batch,
//   L = sum_i w_i l_i / sum_i w_i      (w == nullptr: uniform, L = mean_i l_i),
// and writes dL/d(network output) into *grad when grad is not null.
#ifndef LFD_SDK_NN_LOSSES_H_
#define LFD_SDK_NN_LOSSES_H_

#include "nn/tensor.h"

namespace lfd::nn {

// s_i = w_i / sum_j w_j (1 / batch when w is null), as a 1 x batch row, so that
// L = sum_i s_i l_i. Throws LFD_E_DIMENSION when w has not `batch` entries,
// LFD_E_INVALID_ARGUMENT for a negative or non-finite weight or a zero sum.
RowVector sample_scale(const Vector* w, Eigen::Index batch, const char* what);

// Mean squared error, l_i = mean_d (p_di - t_di)^2 (mean over output dims, no 1/2),
// grad_di = s_i * 2 (p_di - t_di) / D. pred and target are D x B. Throws
// LFD_E_DIMENSION when shapes differ.
float mse_loss(const Matrix& pred, const Matrix& target, const Vector* w, Matrix* grad);

// Unsquared Euclidean distance, l_i = ||p_i - t_i||_2 (VINS's model loss),
// grad_di = s_i (p_di - t_di) / l_i, and 0 for a sample with l_i = 0 (a
// subgradient). Throws LFD_E_DIMENSION when shapes differ.
float l2_norm_loss(const Matrix& pred, const Matrix& target, const Vector* w, Matrix* grad);

// Binary cross-entropy on logits (1 x B) with labels y in {0, 1} (1 x B):
// l_i = y_i softplus(-z_i) + (1 - y_i) softplus(z_i) = -log sigmoid(+-z_i),
// computed stably; grad_i = s_i (sigmoid(z_i) - y_i). Throws LFD_E_DIMENSION
// when the shapes differ or logits has more than one row.
float bce_with_logits(const Matrix& logits, const RowVector& labels, const Vector* w,
                      Matrix* grad);
// softplus(x) = log(1 + e^x), stably.
double softplus(double x);

}  // namespace lfd::nn

#endif  // LFD_SDK_NN_LOSSES_H_
