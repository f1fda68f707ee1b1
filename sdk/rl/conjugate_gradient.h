// Conjugate gradient for A x = b with a matrix-free product v -> A v, A
// symmetric positive definite. TRPO uses it for the natural-gradient direction
// F^-1 g; the soft-expert-guidance dual also needs F^-1 b (SEEDS.md S0).
//
// Starts from x = 0 and stops after max_iterations, when the recursive
// residual reaches ||r|| <= tolerance * ||b||, or when a search direction has
// p^T A p <= 0 (A is not positive definite along p; x so far is returned).
// Pass b as a concrete vector (not an Eigen expression), so that the
// overload is chosen by its type. The float overload works in float throughout (what the policy
// parameters are); the double overload is for small, precise systems.
#ifndef LFD_SDK_RL_CONJUGATE_GRADIENT_H_
#define LFD_SDK_RL_CONJUGATE_GRADIENT_H_

#include <Eigen/Core>
#include <functional>

namespace lfd::rl {

struct CgOptions {
  int max_iterations = 20;   // SEEDS.md: 20 CG steps for TRPO / MCPO
  double tolerance = 1e-10;  // on ||r|| / ||b||
};

enum class CgStatus {
  kConverged,           // ||r|| <= tolerance * ||b|| (also for b = 0)
  kMaxIterations,       // stopped by max_iterations
  kNotPositiveDefinite  // p^T A p <= 0 met; x is the last iterate
};

struct CgStats {
  int iterations = 0;              // products A p computed
  double residual_norm = 0.0;      // ||r|| of the recursive residual at exit
  double relative_residual = 0.0;  // residual_norm / ||b|| (0 for b = 0)
  CgStatus status = CgStatus::kConverged;
};

using MatVecF = std::function<Eigen::VectorXf(const Eigen::VectorXf&)>;
using MatVecD = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

// Returns x with A x ~= b. Throws LFD_E_INVALID_ARGUMENT for max_iterations < 1
// or a negative / non-finite tolerance, LFD_E_DIMENSION when a product has the
// wrong size, LFD_E_NUMERIC when b or a product is not finite.
Eigen::VectorXf conjugate_gradient(const MatVecF& apply_a, const Eigen::VectorXf& b,
                                   const CgOptions& options = CgOptions(),
                                   CgStats* stats = nullptr);
Eigen::VectorXd conjugate_gradient(const MatVecD& apply_a, const Eigen::VectorXd& b,
                                   const CgOptions& options = CgOptions(),
                                   CgStats* stats = nullptr);

}  // namespace lfd::rl

#endif  // LFD_SDK_RL_CONJUGATE_GRADIENT_H_
