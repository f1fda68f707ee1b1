// cartpole (balance) and cartpole_swingup: a cart on a frictionless rail
// and a pole on a hinge, as one btMultiBody (a prismatic and a revolute
// joint: reduced coordinates, so the rail and the hinge hold exactly and
// the state is the Gymnasium one, x and theta). Constants follow
// Gymnasium's CartPole-v1 (cart 1 kg, pole 0.1 kg, half-length 0.5 m,
// force 10 N, 0.02 s per step).
#ifndef LFD_ADAPTERS_BULLET_CARTPOLE_H_
#define LFD_ADAPTERS_BULLET_CARTPOLE_H_

#include <array>

namespace lfd_bullet {

struct CartpoleParams {
  double cart_mass = 1.0;
  double pole_mass = 0.1;
  double half_length = 0.5;  // hinge to the pole's centre of mass
  double gravity = 9.8;
  double step_dt = 0.02;  // one env step
};

// The discrete-time LQR gain K (u = -K s in newtons, s = (x, x_dot,
// theta, theta_dot), theta from upright) of the cart-pole linearized about
// upright, for Q = diag(1, 1, 10, 1), R = 0.1. Solved by iterating the
// Riccati equation; used by the scripted experts.
std::array<double, 4> cartpole_lqr_gain(const CartpoleParams& p);

}  // namespace lfd_bullet

#endif  // LFD_ADAPTERS_BULLET_CARTPOLE_H_
