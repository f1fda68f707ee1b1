#include "nn/mlp.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "nn/activation.h"
#include "nn/kernels.h"

namespace lfd::nn {
namespace {

using RowMajorMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

float init_gain(Activation a) {
  switch (a) {
    case Activation::kRelu: return std::sqrt(2.0f);
    case Activation::kTanh: return 5.0f / 3.0f;
    case Activation::kIdentity: return 1.0f;
  }
  return 1.0f;
}

// Orthogonal out x in matrix (rows or columns orthonormal, whichever fits).
Matrix orthogonal(uint32_t out, uint32_t in, Rng& rng) {
  const Eigen::Index n = std::max(out, in), m = std::min(out, in);
  Eigen::MatrixXd a(n, m);
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = 0; i < n; ++i) a(i, j) = rng.normal();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(n, m);
  const Eigen::MatrixXd& r = qr.matrixQR();
  for (Eigen::Index j = 0; j < m; ++j)
    if (r(j, j) < 0) q.col(j) = -q.col(j);
  if (out >= in) return q.cast<float>();
  return q.transpose().cast<float>();
}

// Per-column layer norm of z (rows x B) in place: z <- gain * zhat + beta,
// storing zhat and 1/std when the caches are given.
template <typename Z>
void layer_norm_forward(Z& z, const Eigen::Map<const Vector>& gain,
                        const Eigen::Map<const Vector>& beta, float* zhat, RowVector* rstd) {
  const float inv_n = 1.0f / static_cast<float>(z.rows());
  for (Eigen::Index j = 0; j < z.cols(); ++j) {
    auto c = z.col(j);
    const float mu = c.sum() * inv_n;
    c.array() -= mu;
    const float r = 1.0f / std::sqrt(c.squaredNorm() * inv_n + kLayerNormEps);
    c *= r;
    if (zhat) Eigen::Map<Vector>(zhat + j * z.rows(), z.rows()) = c;
    if (rstd) (*rstd)(j) = r;
    c = c.cwiseProduct(gain) + beta;
  }
}

}  // namespace

void Mlp::add_layer(uint32_t in, uint32_t out, Activation act, bool ln) {
  Layer l;
  l.in = in;
  l.out = out;
  l.activation = act;
  l.layer_norm = ln;
  layers_.push_back(l);
}

void Mlp::finish_layout() {
  uint64_t total = 0;
  for (const Layer& l : layers_) {
    // in x out < 2^64; the sum is compared with the limit before it grows.
    const uint64_t weights = static_cast<uint64_t>(l.out) * l.in;
    const uint64_t rest = (l.layer_norm ? 3u : 1u) * uint64_t{l.out};
    if (weights > kMaxMlpParameters || rest > kMaxMlpParameters ||
        total + weights + rest > kMaxMlpParameters) {
      total = kMaxMlpParameters + 1;
      break;
    }
    total += weights + rest;
  }
  if (total > kMaxMlpParameters) {
    std::string shape;
    for (const Layer& l : layers_) shape += (shape.empty() ? std::to_string(l.in) : "") + "x" +
                                            std::to_string(l.out);
    fail(LFD_E_CONFIG, "a network of shape %s has over %llu parameters, the most lfd builds",
         shape.c_str(), static_cast<unsigned long long>(kMaxMlpParameters));
  }
  size_t off = 0;
  max_width_ = 0;
  for (Layer& l : layers_) {
    l.w = off;
    off += static_cast<size_t>(l.out) * l.in;
    l.b = off;
    off += l.out;
    if (l.layer_norm) {
      l.gain = off;
      off += l.out;
      l.beta = off;
      off += l.out;
    }
    max_width_ = std::max({max_width_, l.in, l.out});
  }
  params_ = Vector::Zero(static_cast<Eigen::Index>(off));
  grads_ = Vector::Zero(static_cast<Eigen::Index>(off));
  batch_ = -1;
  have_forward_ = false;
}

Mlp::Mlp(const MlpSpec& spec, Rng& rng) {
  if (spec.input_dim == 0 || spec.output_dim == 0)
    fail(LFD_E_INVALID_ARGUMENT, "Mlp: input_dim and output_dim must be > 0, got %u and %u",
         spec.input_dim, spec.output_dim);
  if (!std::isfinite(spec.output_init_scale))
    fail(LFD_E_INVALID_ARGUMENT, "Mlp: output_init_scale must be finite");
  uint32_t in = spec.input_dim;
  for (size_t k = 0; k < spec.hidden.size(); ++k) {
    if (spec.hidden[k] == 0)
      fail(LFD_E_INVALID_ARGUMENT, "Mlp: hidden layer %zu has width 0, expected > 0", k);
    add_layer(in, spec.hidden[k], spec.activation, spec.layer_norm);
    in = spec.hidden[k];
  }
  add_layer(in, spec.output_dim, spec.output_activation, false);
  finish_layout();
  for (size_t k = 0; k < layers_.size(); ++k) {
    const Layer& l = layers_[k];
    const bool last = k + 1 == layers_.size();
    Eigen::Map<Matrix> w(params_.data() + l.w, l.out, l.in);
    if (spec.init == MlpInit::kFanInUniform) {
      const double bound = 1.0 / std::sqrt(static_cast<double>(l.in));
      for (Eigen::Index j = 0; j < w.cols(); ++j)
        for (Eigen::Index i = 0; i < w.rows(); ++i)
          w(i, j) = static_cast<float>(rng.uniform(-bound, bound));
      if (last) w *= spec.output_init_scale;
      for (uint32_t i = 0; i < l.out; ++i)
        params_[static_cast<Eigen::Index>(l.b + i)] = static_cast<float>(rng.uniform(-bound, bound));
    } else {
      const float gain = last ? spec.output_init_scale : init_gain(l.activation);
      w = gain * orthogonal(l.out, l.in, rng);
    }
    if (l.layer_norm) params_.segment(static_cast<Eigen::Index>(l.gain), l.out).setOnes();
  }
}

Mlp Mlp::from_data(const NetworkData& d) {
  d.validate("Mlp::from_data");
  Mlp m;
  for (const LayerData& ld : d.layers) m.add_layer(ld.in, ld.out, ld.activation, ld.layer_norm);
  m.finish_layout();
  for (size_t k = 0; k < d.layers.size(); ++k) {
    const LayerData& ld = d.layers[k];
    const Layer& l = m.layers_[k];
    Eigen::Map<Matrix>(m.params_.data() + l.w, l.out, l.in) =
        Eigen::Map<const RowMajorMatrix>(ld.weight.data(), l.out, l.in);
    std::copy(ld.bias.begin(), ld.bias.end(), m.params_.data() + l.b);
    if (l.layer_norm) {
      std::copy(ld.ln_gain.begin(), ld.ln_gain.end(), m.params_.data() + l.gain);
      std::copy(ld.ln_bias.begin(), ld.ln_bias.end(), m.params_.data() + l.beta);
    }
  }
  return m;
}

NetworkData Mlp::to_data(const std::string& name) const {
  NetworkData d;
  d.name = name;
  for (const Layer& l : layers_) {
    LayerData ld;
    ld.in = l.in;
    ld.out = l.out;
    ld.activation = l.activation;
    ld.layer_norm = l.layer_norm;
    ld.weight.resize(static_cast<size_t>(l.out) * l.in);
    Eigen::Map<RowMajorMatrix>(ld.weight.data(), l.out, l.in) =
        Eigen::Map<const Matrix>(params_.data() + l.w, l.out, l.in);
    ld.bias.assign(params_.data() + l.b, params_.data() + l.b + l.out);
    if (l.layer_norm) {
      ld.ln_gain.assign(params_.data() + l.gain, params_.data() + l.gain + l.out);
      ld.ln_bias.assign(params_.data() + l.beta, params_.data() + l.beta + l.out);
    }
    d.layers.push_back(std::move(ld));
  }
  return d;
}

void Mlp::ensure_batch(Eigen::Index batch) {
  if (batch == batch_) return;
  const size_t n = layers_.size(), b = static_cast<size_t>(batch);
  out_.resize(n - 1);
  zhat_.resize(n);
  rstd_.resize(n);
  for (size_t k = 0; k < n; ++k) {
    if (k + 1 < n) out_[k].reserve(layers_[k].out * b);
    if (layers_[k].layer_norm) {
      zhat_[k].reserve(layers_[k].out * b);
      rstd_[k].resize(batch);
    }
  }
  y_.resize(layers_.back().out, batch);
  x0_.reserve(input_dim() * b);
  dz_.reserve(max_width_ * b);
  dx_.reserve(max_width_ * b);
  batch_ = batch;
}

const Matrix& Mlp::forward(const Matrix& x) {
  if (layers_.empty()) fail(LFD_E_STATE, "Mlp::forward: the network has no layers");
  if (x.rows() != input_dim() || x.cols() == 0)
    fail(LFD_E_DIMENSION, "Mlp::forward: input has %ld rows and %ld columns, expected %u rows "
         "and at least 1 column", static_cast<long>(x.rows()), static_cast<long>(x.cols()),
         input_dim());
  ensure_batch(x.cols());
  const internal::Kernels& kern = internal::kernels();
  const Eigen::Index bsz = x.cols();
  std::copy(x.data(), x.data() + x.size(), x0_.buf.data());
  const float* in = x0_.buf.data();
  for (size_t k = 0; k < layers_.size(); ++k) {
    const Layer& l = layers_[k];
    float* a = out_data(k);
    kern.gemm_nn(l.out, bsz, l.in, params_.data() + l.w, in, a);
    if (l.layer_norm) {
      kern.bias_act(l.out, bsz, params_.data() + l.b, Activation::kIdentity, a);
      const Eigen::Map<const Vector> g(params_.data() + l.gain, l.out);
      const Eigen::Map<const Vector> be(params_.data() + l.beta, l.out);
      Eigen::Map<Matrix> am(a, l.out, bsz);
      layer_norm_forward(am, g, be, zhat_[k].buf.data(), &rstd_[k]);
      activation_forward(l.activation, a, static_cast<size_t>(l.out) * bsz);
    } else {
      kern.bias_act(l.out, bsz, params_.data() + l.b, l.activation, a);
    }
    in = a;
  }
  have_forward_ = true;
  return y_;
}

const Matrix& Mlp::forward_output() const {
  if (!have_forward_) fail(LFD_E_STATE, "Mlp::forward_output before any forward");
  return y_;
}

void Mlp::backward(const Matrix& grad_out, Matrix* grad_in) {
  if (!have_forward_) fail(LFD_E_STATE, "Mlp::backward: call forward first");
  if (grad_out.rows() != output_dim() || grad_out.cols() != batch_)
    fail(LFD_E_DIMENSION, "Mlp::backward: grad_out is %ldx%ld, expected %ux%ld (the forward "
         "batch)", static_cast<long>(grad_out.rows()), static_cast<long>(grad_out.cols()),
         output_dim(), static_cast<long>(batch_));
  const internal::Kernels& kern = internal::kernels();
  const Eigen::Index bsz = batch_;
  // g: gradient w.r.t. the current layer's output, in dx_ (ping) or dz_ (pong).
  float* gbuf = dx_.buf.data();
  float* zbuf = dz_.buf.data();
  Eigen::Map<Matrix>(gbuf, output_dim(), bsz) = grad_out;
  for (size_t kk = layers_.size(); kk-- > 0;) {
    const Layer& l = layers_[kk];
    Eigen::Map<Matrix> g(gbuf, l.out, bsz);
    kern.act_backward(l.out, bsz, out_data(kk), l.activation, gbuf);
    float* dzp = gbuf;
    if (l.layer_norm) {
      Eigen::Map<Matrix> dz(zbuf, l.out, bsz);
      const Eigen::Map<const Matrix> zh(zhat_[kk].buf.data(), l.out, bsz);
      const Eigen::Map<const Vector> gain(params_.data() + l.gain, l.out);
      Eigen::Map<Vector>(grads_.data() + l.gain, l.out) += g.cwiseProduct(zh).rowwise().sum();
      Eigen::Map<Vector>(grads_.data() + l.beta, l.out) += g.rowwise().sum();
      const float inv_n = 1.0f / static_cast<float>(l.out);
      for (Eigen::Index j = 0; j < bsz; ++j) {
        auto dzh = dz.col(j);
        dzh = g.col(j).cwiseProduct(gain);
        const float m1 = dzh.sum() * inv_n;
        const float m2 = dzh.dot(zh.col(j)) * inv_n;
        dzh = rstd_[kk](j) * (dzh.array() - m1 - zh.col(j).array() * m2).matrix();
      }
      dzp = zbuf;
    }
    const float* x = kk == 0 ? x0_.buf.data() : out_data(kk - 1);
    kern.gemm_nt_acc(l.out, l.in, bsz, dzp, x, grads_.data() + l.w);
    kern.row_sum_acc(l.out, bsz, dzp, grads_.data() + l.b);
    if (kk > 0) {
      // The previous layer's gradient goes to whichever buffer dz does not use.
      float* next = (dzp == dx_.buf.data()) ? dz_.buf.data() : dx_.buf.data();
      kern.gemm_tn(l.in, bsz, l.out, params_.data() + l.w, dzp, next);
      gbuf = next;
      zbuf = (next == dx_.buf.data()) ? dz_.buf.data() : dx_.buf.data();
    } else if (grad_in) {
      grad_in->resize(l.in, bsz);
      kern.gemm_tn(l.in, bsz, l.out, params_.data() + l.w, dzp, grad_in->data());
    }
  }
}

void Mlp::infer(const float* x, float* y, float* scratch) const {
  const internal::Kernels& kern = internal::kernels();
  const float* in = x;
  float* bufs[2] = {scratch, scratch + max_width_};
  for (size_t k = 0; k < layers_.size(); ++k) {
    const Layer& l = layers_[k];
    float* outp = (k + 1 == layers_.size()) ? y : bufs[k & 1];
    kern.gemv_bias(l.out, l.in, params_.data() + l.w, in, params_.data() + l.b, outp);
    Eigen::Map<Vector> o(outp, l.out);
    if (l.layer_norm) {
      const float inv_n = 1.0f / static_cast<float>(l.out);
      const float mu = o.sum() * inv_n;
      o.array() -= mu;
      const float r = 1.0f / std::sqrt(o.squaredNorm() * inv_n + kLayerNormEps);
      o = (r * o).cwiseProduct(Eigen::Map<const Vector>(params_.data() + l.gain, l.out)) +
          Eigen::Map<const Vector>(params_.data() + l.beta, l.out);
    }
    activation_forward(l.activation, outp, l.out);
    in = outp;
  }
}

void Mlp::infer_batch(const Matrix& x, Matrix& y, InferWorkspace* ws) const {
  if (layers_.empty()) fail(LFD_E_STATE, "Mlp::infer_batch: the network has no layers");
  if (x.rows() != input_dim())
    fail(LFD_E_DIMENSION, "Mlp::infer_batch: input has %ld rows, expected %u",
         static_cast<long>(x.rows()), input_dim());
  const internal::Kernels& kern = internal::kernels();
  InferWorkspace local;
  if (ws == nullptr) ws = &local;
  const Eigen::Index bsz = x.cols();
  const size_t need = static_cast<size_t>(max_width_) * static_cast<size_t>(bsz);
  float* bufs[2] = {ws->ping.reserve(need), ws->pong.reserve(need)};
  y.resize(layers_.back().out, bsz);
  const float* in = x.data();
  for (size_t k = 0; k < layers_.size(); ++k) {
    const Layer& l = layers_[k];
    float* next = (k + 1 == layers_.size()) ? y.data() : bufs[k & 1];
    kern.gemm_nn(l.out, bsz, l.in, params_.data() + l.w, in, next);
    if (l.layer_norm) {
      kern.bias_act(l.out, bsz, params_.data() + l.b, Activation::kIdentity, next);
      Eigen::Map<Matrix> nm(next, l.out, bsz);
      layer_norm_forward(nm, Eigen::Map<const Vector>(params_.data() + l.gain, l.out),
                         Eigen::Map<const Vector>(params_.data() + l.beta, l.out), nullptr,
                         nullptr);
      activation_forward(l.activation, next, static_cast<size_t>(l.out) * bsz);
    } else {
      kern.bias_act(l.out, bsz, params_.data() + l.b, l.activation, next);
    }
    in = next;
  }
}

}  // namespace lfd::nn
