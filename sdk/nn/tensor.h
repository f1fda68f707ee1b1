// The matrix types of lfd::nn. A batch is features x batch: one COLUMN per
// sample, so a per-sample quantity is a row vector.
#ifndef LFD_SDK_NN_TENSOR_H_
#define LFD_SDK_NN_TENSOR_H_

#include <Eigen/Core>

namespace lfd::nn {

using Matrix = Eigen::MatrixXf;
using Vector = Eigen::VectorXf;
using RowVector = Eigen::RowVectorXf;

}  // namespace lfd::nn

#endif  // LFD_SDK_NN_TENSOR_H_
