// The demonstration discrepancy D(theta) of soft expert guidance (Jing et
// al., AAAI 2020; SEEDS.md §1.1-1.2) at the demonstrated states, as the
// authors' code computes it, with its gradient b in policy_get_params layout
// (rl/fisher.h; the log-std part is zero: D depends on the policy mean):
//   kL2   mean over demonstrated steps and action coordinates of
//         (mu_theta(s_i) - a_i)^2 (RLFrame's "l2": the MSE of the mean);
//   kMmd  the unbiased MMD^2 between {(s_i, mu_theta(s_i))} and {(s_i, a_i)}
//         with the Gaussian kernel k(x, y) = exp(-|x - y|^2 / (2 sigma^2)).
#ifndef LFD_SDK_RL_DEMO_DISCREPANCY_H_
#define LFD_SDK_RL_DEMO_DISCREPANCY_H_

#include <cstdint>
#include <string>

#include "core/rng.h"
#include "nn/tensor.h"
#include "rl/fisher.h"

namespace lfd::rl {

// Unbiased MMD^2 (Gretton et al., 2012, Eq. 3) between the columns of X (d x
// n) and Y (d x m), n, m >= 2, Gaussian kernel of bandwidth sigma:
//   1/(n(n-1)) sum_{i!=j} k(x_i, x_j) + 1/(m(m-1)) sum_{i!=j} k(y_i, y_j)
//   - 2/(nm) sum_{i,j} k(x_i, y_j).
// With grad_x, also dMMD^2/dX (d x n). Throws LFD_E_INVALID_ARGUMENT for
// fewer than 2 columns, other row counts or sigma <= 0.
double mmd2_unbiased(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, double sigma,
                     Eigen::MatrixXd* grad_x = nullptr);

enum class DiscrepancyKind { kL2, kMmd };
// "l2" | "mmd" (LFD_E_CONFIG naming the choices).
DiscrepancyKind parse_discrepancy(const std::string& s);

struct DiscrepancyOptions {
  DiscrepancyKind kind = DiscrepancyKind::kMmd;
  // sigma of the MMD kernel (RLFrame: 1); <= 0: the median heuristic, the
  // median distance between the demonstrated (s, a) pairs (at most 1000 of
  // them), so that the kernel sees the task's scale.
  double bandwidth = 1.0;
  uint32_t samples = 0;    // demonstrated steps used per evaluation; 0 = all
};

class DemoDiscrepancy {
 public:
  DemoDiscrepancy() = default;
  // obs: the demonstrated states as the policy sees them (normalized),
  // obs_dim x N; act: the demonstrated actions, act_dim x N. Throws
  // LFD_E_INVALID_ARGUMENT for N < 2 or mismatched columns.
  DemoDiscrepancy(const DiscrepancyOptions& o, nn::Matrix obs, nn::Matrix act);

  // Draws the subset of demonstrated steps the next evaluations use (all of
  // them when samples is 0 or >= N).
  void resample(Rng& rng);
  // D at the policy's current parameters; with grad, b (overwrites the
  // network's gradients).
  double evaluate(const PolicyRef& policy, nn::Vector* grad = nullptr);

  size_t size() const { return static_cast<size_t>(obs_.cols()); }
  // The kernel bandwidth in use (the median heuristic's when asked for).
  double bandwidth() const { return sigma_; }
  const DiscrepancyOptions& options() const { return opt_; }

 private:
  DiscrepancyOptions opt_;
  nn::Matrix obs_, act_;      // all demonstrated steps
  nn::Matrix sub_obs_;        // the current subset
  Eigen::MatrixXd sub_act_;   // its actions (double)
  Eigen::MatrixXd sub_sdist_; // |s_i - s_j|^2 of the subset (MMD)
  double yy_ = 0;             // the demo-demo term of the subset (MMD), cached
  double sigma_ = 1.0;
};

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_DEMO_DISCREPANCY_H_
