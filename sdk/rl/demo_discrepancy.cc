#include "rl/demo_discrepancy.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"

namespace lfd::rl {
namespace {

// Squared distances between the columns of A (d x n) and B (d x m).
Eigen::MatrixXd sq_dist(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::VectorXd a2 = A.colwise().squaredNorm().transpose();
  const Eigen::RowVectorXd b2 = B.colwise().squaredNorm();
  Eigen::MatrixXd d = (-2.0 * A.transpose() * B).colwise() + a2;
  d.rowwise() += b2;
  return d.cwiseMax(0.0);
}

// The unbiased MMD^2 of the header with every squared distance increased by
// an extra term: sxx (n x n), sxy (n x m), syy (m x m) or none. The demo-
// state form adds |s_i - s_j|^2 to all three (x and y share their states).
// grad_x: d/dX. yy_cached: the demo-demo term when already known.
double mmd2_core(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const Eigen::MatrixXd* sxx,
                 const Eigen::MatrixXd* sxy, const Eigen::MatrixXd* syy, double sigma,
                 const double* yy_cached, Eigen::MatrixXd* grad_x) {
  const Eigen::Index n = X.cols(), m = Y.cols();
  const double inv2s2 = 1.0 / (2 * sigma * sigma);
  Eigen::MatrixXd kxx = sq_dist(X, X), kxy = sq_dist(X, Y);
  if (sxx) kxx += *sxx;
  if (sxy) kxy += *sxy;
  kxx = (-inv2s2 * kxx).array().exp().matrix();
  kxy = (-inv2s2 * kxy).array().exp().matrix();
  kxx.diagonal().setZero();
  double yy;
  if (yy_cached) {
    yy = *yy_cached;
  } else {
    Eigen::MatrixXd kyy = sq_dist(Y, Y);
    if (syy) kyy += *syy;
    kyy = (-inv2s2 * kyy).array().exp().matrix();
    kyy.diagonal().setZero();
    yy = kyy.sum() / static_cast<double>(m * (m - 1));
  }
  const double cxx = 1.0 / static_cast<double>(n * (n - 1)), cxy = 2.0 / static_cast<double>(n * m);
  const double value = cxx * kxx.sum() + yy - cxy * kxy.sum();
  if (grad_x) {
    // d k(x_i, z) / d x_i = -k (x_i - z) / sigma^2; each (i, j) pair of kxx
    // appears twice.
    const double inv_s2 = 1.0 / (sigma * sigma);
    const Eigen::VectorXd rxx = kxx.rowwise().sum(), rxy = kxy.rowwise().sum();
    *grad_x = -2 * cxx * inv_s2 * (X * rxx.asDiagonal() - X * kxx) +
              cxy * inv_s2 * (X * rxy.asDiagonal() - Y * kxy.transpose());
  }
  return value;
}

void check_mmd_args(Eigen::Index dx, Eigen::Index dy, Eigen::Index n, Eigen::Index m,
                    double sigma) {
  if (n < 2 || m < 2 || dx != dy || !(sigma > 0) || !std::isfinite(sigma))
    fail(LFD_E_INVALID_ARGUMENT, "MMD: %lld x %lld and %lld x %lld samples, bandwidth %g (need "
         "the same rows, at least 2 columns each, bandwidth > 0)", static_cast<long long>(dx),
         static_cast<long long>(n), static_cast<long long>(dy), static_cast<long long>(m), sigma);
}

}  // namespace

double mmd2_unbiased(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, double sigma,
                     Eigen::MatrixXd* grad_x) {
  check_mmd_args(X.rows(), Y.rows(), X.cols(), Y.cols(), sigma);
  return mmd2_core(X, Y, nullptr, nullptr, nullptr, sigma, nullptr, grad_x);
}

DiscrepancyKind parse_discrepancy(const std::string& s) {
  if (s == "l2") return DiscrepancyKind::kL2;
  if (s == "mmd") return DiscrepancyKind::kMmd;
  fail(LFD_E_CONFIG, "demonstration discrepancy '%s' is unknown; expected l2 or mmd", s.c_str());
}

DemoDiscrepancy::DemoDiscrepancy(const DiscrepancyOptions& o, nn::Matrix obs, nn::Matrix act)
    : opt_(o), obs_(std::move(obs)), act_(std::move(act)) {
  if (obs_.cols() < 2 || obs_.cols() != act_.cols())
    fail(LFD_E_INVALID_ARGUMENT, "demonstration discrepancy: %lld states and %lld actions (need "
         "the same number, at least 2)", static_cast<long long>(obs_.cols()),
         static_cast<long long>(act_.cols()));
  sigma_ = o.bandwidth;
  if (o.kind == DiscrepancyKind::kMmd && !(o.bandwidth > 0)) {
    // The median heuristic over an evenly spaced subset of the pairs.
    const Eigen::Index n = obs_.cols(), m = std::min<Eigen::Index>(n, 1000);
    Eigen::MatrixXd z(obs_.rows() + act_.rows(), m);
    for (Eigen::Index j = 0; j < m; ++j) {
      const Eigen::Index c = j * n / m;
      z.col(j) << obs_.col(c).cast<double>(), act_.col(c).cast<double>();
    }
    const Eigen::MatrixXd d2 = sq_dist(z, z);
    std::vector<double> dist;
    dist.reserve(static_cast<size_t>(m * (m - 1) / 2));
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::Index j = i + 1; j < m; ++j) dist.push_back(std::sqrt(d2(i, j)));
    std::nth_element(dist.begin(), dist.begin() + static_cast<std::ptrdiff_t>(dist.size() / 2),
                     dist.end());
    sigma_ = dist[dist.size() / 2];
    if (!(sigma_ > 0)) sigma_ = 1.0;  // all pairs equal: any scale will do
  }
  if (o.kind == DiscrepancyKind::kMmd) check_mmd_args(1, 1, 2, 2, sigma_);
  Rng none(0);
  resample(none);
}

void DemoDiscrepancy::resample(Rng& rng) {
  const size_t n = size();
  std::vector<uint32_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0u);
  if (opt_.samples > 0 && opt_.samples < n) {
    for (size_t i = 0; i < opt_.samples; ++i)
      std::swap(idx[i], idx[i + rng.uniform_int(n - i)]);
    idx.resize(opt_.samples);
  }
  sub_obs_.resize(obs_.rows(), static_cast<Eigen::Index>(idx.size()));
  sub_act_.resize(act_.rows(), static_cast<Eigen::Index>(idx.size()));
  for (size_t j = 0; j < idx.size(); ++j) {
    sub_obs_.col(static_cast<Eigen::Index>(j)) = obs_.col(idx[j]);
    sub_act_.col(static_cast<Eigen::Index>(j)) = act_.col(idx[j]).cast<double>();
  }
  if (opt_.kind == DiscrepancyKind::kMmd) {
    const Eigen::MatrixXd s = sub_obs_.cast<double>();
    sub_sdist_ = sq_dist(s, s);
    Eigen::MatrixXd kyy = sq_dist(sub_act_, sub_act_) + sub_sdist_;
    kyy = (-kyy / (2 * sigma_ * sigma_)).array().exp().matrix();
    kyy.diagonal().setZero();
    const double m = static_cast<double>(idx.size());
    yy_ = kyy.sum() / (m * (m - 1));
  }
}

double DemoDiscrepancy::evaluate(const PolicyRef& p, nn::Vector* grad) {
  check_policy(p, "demonstration discrepancy");
  nn::Matrix out;
  if (grad) out = p.net->forward(sub_obs_);
  else p.net->infer_batch(sub_obs_, out);
  if (p.head.categorical)
    fail(LFD_E_UNSUPPORTED, "demonstration discrepancy needs a Gaussian policy (box actions)");
  const Eigen::Index ad = sub_act_.rows(), n = sub_act_.cols();
  if (out.rows() < ad)
    fail(LFD_E_DIMENSION, "demonstration discrepancy: the policy gives %lld outputs for %lld "
         "action values", static_cast<long long>(out.rows()), static_cast<long long>(ad));
  const Eigen::MatrixXd mu = out.topRows(ad).cast<double>();
  double value;
  Eigen::MatrixXd g;
  if (opt_.kind == DiscrepancyKind::kL2) {
    const Eigen::MatrixXd diff = mu - sub_act_;
    const double cnt = static_cast<double>(ad * n);
    value = diff.squaredNorm() / cnt;
    if (grad) g = 2.0 / cnt * diff;
  } else {
    value = mmd2_core(mu, sub_act_, &sub_sdist_, &sub_sdist_, nullptr, sigma_, &yy_,
                      grad ? &g : nullptr);
  }
  if (grad) {
    nn::Matrix gout = nn::Matrix::Zero(out.rows(), out.cols());
    gout.topRows(ad) = g.cast<float>();
    p.net->zero_grad();
    p.net->backward(gout);
    grad->setZero(static_cast<Eigen::Index>(policy_num_params(p)));
    grad->head(static_cast<Eigen::Index>(p.net->num_params())) = p.net->grads();
  }
  return value;
}

}  // namespace lfd::rl
