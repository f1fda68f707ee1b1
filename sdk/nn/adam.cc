#include "nn/adam.h"

#include <cmath>

#include "core/error.h"
#include "nn/kernels.h"

namespace lfd::nn {
namespace {

void check_option(float v, const char* name, bool below_one) {
  if (!std::isfinite(v) || v < 0.0f || (below_one && v >= 1.0f))
    fail(LFD_E_INVALID_ARGUMENT, "Adam: option %s = %g, expected a finite value in %s", name,
         static_cast<double>(v), below_one ? "[0, 1)" : "[0, inf)");
}

}  // namespace

Adam::Adam(size_t n, const Options& o) : opt_(o) {
  check_option(o.lr, "lr", false);
  check_option(o.beta1, "beta1", true);
  check_option(o.beta2, "beta2", true);
  check_option(o.eps, "eps", false);
  check_option(o.weight_decay, "weight_decay", false);
  check_option(o.max_grad_norm, "max_grad_norm", false);
  m_ = Vector::Zero(static_cast<Eigen::Index>(n));
  v_ = Vector::Zero(static_cast<Eigen::Index>(n));
}

void Adam::set_lr(float lr) {
  check_option(lr, "lr", false);
  opt_.lr = lr;
}

void Adam::step(Eigen::Ref<Vector> params, Eigen::Ref<Vector> grads) {
  const Eigen::Index n = m_.size();
  if (params.size() != n || grads.size() != n)
    fail(LFD_E_DIMENSION, "Adam::step: got %ld parameters and %ld gradients, expected %ld",
         static_cast<long>(params.size()), static_cast<long>(grads.size()), static_cast<long>(n));
  const float norm = grads.norm();
  if (!std::isfinite(norm))
    fail(LFD_E_NUMERIC, "Adam::step: the gradient norm is not finite (training diverged)");
  last_grad_norm_ = norm;
  if (opt_.max_grad_norm > 0.0f && norm > opt_.max_grad_norm)
    grads *= opt_.max_grad_norm / (norm + 1e-6f);

  ++t_;
  const double t = static_cast<double>(t_);
  const float b1 = opt_.beta1, b2 = opt_.beta2;
  const float step_size = static_cast<float>(opt_.lr / (1.0 - std::pow(double(b1), t)));
  const float inv_sqrt_bc2 = static_cast<float>(1.0 / std::sqrt(1.0 - std::pow(double(b2), t)));
  const float eps = opt_.eps;
  const float l2 = opt_.decoupled ? 0.0f : opt_.weight_decay;
  const float shrink = opt_.decoupled ? 1.0f - opt_.lr * opt_.weight_decay : 1.0f;
  internal::kernels().adam(n, params.data(), grads.data(), m_.data(), v_.data(), b1, b2,
                           step_size, inv_sqrt_bc2, eps, l2, shrink);
}

void Adam::restore(const Vector& m, const Vector& v, uint64_t t) {
  if (m.size() != m_.size() || v.size() != v_.size())
    fail(LFD_E_DIMENSION, "Adam::restore: got %ld and %ld moments, expected %ld",
         static_cast<long>(m.size()), static_cast<long>(v.size()), static_cast<long>(m_.size()));
  if (!m.allFinite() || !v.allFinite() || (v.array() < 0.0f).any())
    fail(LFD_E_NUMERIC, "Adam::restore: moments must be finite and v >= 0");
  m_ = m;
  v_ = v;
  t_ = t;
}

}  // namespace lfd::nn
