#include "cartpole.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <algorithm>
#include <cmath>

#include "adapter_error.h"
#include "bt_tasks.h"

namespace lfd_bullet {

namespace {

using Mat4 = std::array<double, 16>;
using Vec4 = std::array<double, 4>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kThetaLimit = 12.0 * kPi / 180.0;  // balance: |theta| beyond ends
constexpr double kXLimit = 2.4;                     // both: |x| beyond ends
constexpr double kTimestep = 0.005;                 // per stepSimulation call
constexpr int kSubsteps = 4;                        // 0.02 s per env step
// swing-up: "upright" as dm_control's sparse cartpole swing-up counts it.
constexpr double kUprightCos = 0.995;
constexpr double kCentered = 0.25;
constexpr uint32_t kSuccessStreak = 100;  // steps upright at the end (2 s)

Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) c[i * 4 + j] += a[i * 4 + k] * b[k * 4 + j];
  return c;
}

Vec4 mulv(const Mat4& a, const Vec4& v) {
  Vec4 r{};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) r[i] += a[i * 4 + k] * v[k];
  return r;
}

Mat4 transpose(const Mat4& a) {
  Mat4 t{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) t[i * 4 + j] = a[j * 4 + i];
  return t;
}

double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

std::array<double, 4> cartpole_lqr_gain(const CartpoleParams& p) {
  // Linearization about upright (Gymnasium's cart-pole equations, a rod of
  // half-length l): theta_dd = (g theta - u/(M+m)) / den, den =
  // l (4/3 - m/(M+m)); x_dd = u/(M+m) - m l theta_dd / (M+m).
  const double mt = p.cart_mass + p.pole_mass;
  const double l = p.half_length;
  const double den = l * (4.0 / 3.0 - p.pole_mass / mt);
  const double b_th = p.gravity / den, d_th = -1.0 / (mt * den);
  const double a_x = -p.pole_mass * l * b_th / mt, c_x = 1.0 / mt - p.pole_mass * l * d_th / mt;
  Mat4 ac{};
  ac[0 * 4 + 1] = 1;
  ac[1 * 4 + 2] = a_x;
  ac[2 * 4 + 3] = 1;
  ac[3 * 4 + 2] = b_th;
  const Vec4 bc = {0, c_x, 0, d_th};
  // Zero-order hold: A = exp(Ac dt), B = sum Ac^k dt^(k+1)/(k+1)! Bc.
  Mat4 a{}, term{};
  for (int i = 0; i < 4; ++i) a[i * 5] = term[i * 5] = 1;
  Mat4 bsum = term;  // sum of Ac^k dt^(k+1)/(k+1)!, starting with I dt
  for (double& v : bsum) v *= p.step_dt;
  for (int k = 1; k < 20; ++k) {
    term = mul(term, ac);
    for (double& v : term) v *= p.step_dt / k;
    for (int i = 0; i < 16; ++i) {
      a[i] += term[i];
      bsum[i] += term[i] * p.step_dt / (k + 1);
    }
  }
  const Vec4 b = mulv(bsum, bc);
  const Vec4 q = {1, 1, 10, 1};
  const double r = 0.1;
  Mat4 pm{};
  for (int i = 0; i < 4; ++i) pm[i * 5] = q[i];
  Vec4 k{};
  const Mat4 at = transpose(a);
  for (int it = 0; it < 5000; ++it) {
    const Vec4 pb = mulv(pm, b);  // P B
    double s = r;
    for (int i = 0; i < 4; ++i) s += b[i] * pb[i];
    // K = (R + B'PB)^-1 B'PA
    const Mat4 pa = mul(pm, a);
    Vec4 kn{};
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 4; ++i) kn[j] += b[i] * pa[i * 4 + j];
      kn[j] /= s;
    }
    // P = Q + A'PA - A'PB K
    Mat4 next = mul(at, pa);
    const Vec4 apb = mulv(at, pb);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) next[i * 4 + j] -= apb[i] * kn[j];
    for (int i = 0; i < 4; ++i) next[i * 5] += q[i];
    double change = 0;
    for (int j = 0; j < 4; ++j) change = std::max(change, std::fabs(kn[j] - k[j]));
    pm = next;
    k = kn;
    if (change < 1e-12) break;
  }
  return k;
}

namespace {

class Cartpole : public BtTask {
 public:
  Cartpole(lfd_adapter::Options& opts, bool swingup)
      : BtTask(/*multibody=*/true, CartpoleParams().gravity, kTimestep, kSubsteps),
        swingup_(swingup) {
    const uint32_t horizon = read_horizon(opts, 500);
    force_ = opts.get_double("force", 10.0, 0.1, 1000.0, "newtons at action 1");
    noise_ = opts.get_double("reset_noise", 0.05, 0.0, 0.5,
                             "half-width of the uniform noise on the initial state");
    if (swingup_)
      sparse_ =
          opts.get_choice("reward", "dense", {"dense", "sparse"}, "reward variant") == "sparse";
    note_option("horizon", double(horizon), 500.0);
    note_option("force", force_, 10.0);
    note_option("reset_noise", noise_, 0.05);
    if (swingup_) note_option("reward", std::string(sparse_ ? "sparse" : "dense"), "dense");
    gain_ = cartpole_lqr_gain(params_);

    shape_.name = swingup_ ? "bullet:cartpole_swingup" : "bullet:cartpole";
    shape_.horizon = horizon;
    shape_.act_dim = 1;
    shape_.has_expert = true;
    if (swingup_) {
      shape_.obs_dim = 5;
      shape_.fields = {
          {"cart_pos", 0, 1}, {"cart_vel", 1, 1}, {"pole_cos_sin", 2, 2}, {"pole_angvel", 4, 1}};
    } else {
      shape_.obs_dim = 4;
      shape_.fields = {
          {"cart_pos", 0, 1}, {"cart_vel", 1, 1}, {"pole_angle", 2, 1}, {"pole_angvel", 3, 1}};
    }
    init_shape();
  }

  void expert_act(const float* obs, float* act) override {
    double x, xd, th, thd;
    if (swingup_) {
      x = obs[0];
      xd = obs[1];
      th = std::atan2(obs[3], obs[2]);
      thd = obs[4];
    } else {
      x = obs[0];
      xd = obs[1];
      th = wrap_angle(obs[2]);
      thd = obs[3];
    }
    double f;
    if (std::fabs(th) < 0.6) {
      f = -(gain_[0] * x + gain_[1] * xd + gain_[2] * th + gain_[3] * thd);
    } else {
      // Energy pumping (Astrom & Furuta): with the pole's energy E (0 when
      // upright at rest), a cart acceleration k E theta_dot cos(theta)
      // drives E to 0; plus a spring that keeps the cart near the middle.
      const CartpoleParams& p = params_;
      const double l = p.half_length, m = p.pole_mass;
      const double e =
          0.5 * (4.0 / 3.0) * m * l * l * thd * thd + m * p.gravity * l * (std::cos(th) - 1.0);
      double acc = 40.0 * e * thd * std::cos(th);
      acc = std::max(-6.0, std::min(6.0, acc)) - 1.0 * x - 1.5 * xd;
      f = (p.cart_mass + p.pole_mass) * acc;
    }
    act[0] = static_cast<float>(std::max(-1.0, std::min(1.0, f / force_)));
  }

 protected:
  void build(OwnedWorld& w) override {
    const CartpoleParams& p = params_;
    auto* mb = new btMultiBody(2, 1.0f, btVector3(1, 1, 1), /*fixedBase=*/true,
                               /*canSleep=*/false);
    mb->setupPrismatic(0, static_cast<btScalar>(p.cart_mass), btVector3(0.1f, 0.1f, 0.1f), -1,
                       btQuaternion::getIdentity(), btVector3(1, 0, 0), btVector3(0, 0, 0),
                       btVector3(0, 0, 0), true);
    const double len = 2 * p.half_length;
    const btScalar rod = static_cast<btScalar>(p.pole_mass * len * len / 12.0);
    mb->setupRevolute(1, static_cast<btScalar>(p.pole_mass), btVector3(rod, rod, 1e-6f), 0,
                      btQuaternion::getIdentity(), btVector3(0, 1, 0), btVector3(0, 0, 0),
                      btVector3(0, 0, static_cast<btScalar>(p.half_length)), true);
    mb->finalizeMultiDof();
    // Frictionless like Gymnasium's; the velocity clamp (default 100) is
    // raised above the safety bound so a blow-up is seen, not hidden.
    mb->setLinearDamping(0);
    mb->setAngularDamping(0);
    mb->setMaxCoordinateVelocity(static_cast<btScalar>(2 * kDefaultMaxVelocity));
    mb_ = w.add_multibody(mb);
  }

  void on_reset(lfd_adapter::Rng& rng) override {
    double s[4];
    for (double& v : s) v = rng.uniform(-noise_, noise_);
    mb_->setJointPos(0, static_cast<btScalar>(s[0]));
    mb_->setJointVel(0, static_cast<btScalar>(s[1]));
    mb_->setJointPos(1, static_cast<btScalar>(swingup_ ? kPi + s[2] : s[2]));
    mb_->setJointVel(1, static_cast<btScalar>(s[3]));
    streak_ = 0;
    settle_bodies();
  }

  void apply_action(const float* act) override {
    mb_->addJointTorque(0, static_cast<btScalar>(force_ * act[0]));
  }

  void evaluate(const float* act, float* reward, uint32_t* end_flags) override {
    const double x = mb_->getJointPos(0);
    const double th = mb_->getJointPos(1);
    if (!swingup_) {
      *reward = 1.0f;  // Gymnasium: also on the step that ends the episode
      if (std::fabs(x) > kXLimit || std::fabs(wrap_angle(th)) > kThetaLimit)
        *end_flags = LFD_END_TERMINATED;
      else if (at_horizon())
        *end_flags = LFD_END_TRUNCATED | LFD_END_SUCCESS;
      return;
    }
    const double c = std::cos(th);
    const bool upright = c > kUprightCos && std::fabs(x) < kCentered;
    streak_ = upright ? streak_ + 1 : 0;
    if (sparse_) {
      *reward = upright ? 1.0f : 0.0f;
    } else {
      // dm_control-like smooth terms, each in [0, 1]: upright, centred,
      // small control.
      const double a = act[0];
      const double r = 0.5 * (1 + c) * 0.5 * (1 + std::exp(-x * x)) * (4 + (1 - a * a)) / 5;
      *reward = static_cast<float>(r);
    }
    if (std::fabs(x) > kXLimit)
      *end_flags = LFD_END_TERMINATED;
    else if (at_horizon() && streak_ >= kSuccessStreak)
      *end_flags = LFD_END_TRUNCATED | LFD_END_SUCCESS;
  }

  void observe(float* obs) const override {
    const double th = mb_->getJointPos(1);
    obs[0] = static_cast<float>(mb_->getJointPos(0));
    obs[1] = static_cast<float>(mb_->getJointVel(0));
    if (swingup_) {
      obs[2] = static_cast<float>(std::cos(th));
      obs[3] = static_cast<float>(std::sin(th));
      obs[4] = static_cast<float>(mb_->getJointVel(1));
    } else {
      obs[2] = static_cast<float>(th);
      obs[3] = static_cast<float>(mb_->getJointVel(1));
    }
  }

  uint32_t extra_state_dim() const override { return swingup_ ? 1 : 0; }
  void get_extra_state(double* out) const override {
    if (swingup_) out[0] = streak_;
  }
  void set_extra_state(const double* in) override {
    if (swingup_) streak_ = static_cast<uint32_t>(std::max(0.0, std::min(1e9, in[0])));
  }

 private:
  const CartpoleParams params_;
  const bool swingup_;
  double force_ = 10.0;
  double noise_ = 0.05;
  bool sparse_ = false;
  std::array<double, 4> gain_{};
  btMultiBody* mb_ = nullptr;
  uint32_t streak_ = 0;  // swing-up: consecutive upright steps
};

}  // namespace

std::unique_ptr<BtTask> make_cartpole(lfd_adapter::Options& opts, bool swingup) {
  return std::make_unique<Cartpole>(opts, swingup);
}

}  // namespace lfd_bullet
