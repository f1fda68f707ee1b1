/*
 * bullet_host.cc -- a Bullet host that owns its world and lets lfd learn from it.
 *
 * The Bullet twin of mujoco_host.c. Copy this file when your program already has a
 * btDiscreteDynamicsWorld and its own loop. It shows, against include/lfd/lfd.h and
 * include/lfd/lfd_bullet.h (C calls; C++ only because Bullet is C++):
 *
 *   1. the host builds its world (a ball on the ground that must be pushed to a target
 *      and kept there) and runs its own loop with a noisy PD controller, choosing a new
 *      target each episode;
 *   2. lfd_bullet_recorder_* turns that loop into demonstrations: the host tells the
 *      recorder its target (lfd_bullet_recorder_set_goal), and after each of its steps
 *      the recorder reads observation, reward, termination and success through a
 *      mapping text (docs/envs/bullet.md, "Bullet mapping"); the dataset gets the
 *      mapping's action bounds, so behavior cloning keeps its actions inside them;
 *   3. behavior cloning ("bc", squash=tanh) on those demonstrations;
 *   4. lfd_bullet_env_attach on the host's *same* world, with the same mapping: each
 *      reset draws the start (reset_noise lines) and the target (goal ... uniform) from
 *      the seed, so lfd_evaluate's episodes differ; then the host runs the policy in
 *      the attached env on a target of its own (lfd_bullet_env_set_goal). The world
 *      stays the host's (lfd adds, removes and deletes nothing) and the host steps it
 *      again after the env is gone.
 *
 * Build: c++ -I<lfd>/include -I/usr/include/bullet bullet_host.cc -llfd_bullet -llfd \
 *        -lBulletDynamics -lBulletCollision -lLinearMath
 * Run:   bullet_host [--episodes N] [--steps N]
 * Exit status: 0 if the policy succeeds in at least half of the evaluation episodes (a
 * do-nothing controller never does), 1 if a call failed, 3 if it does not, 64 bad usage.
 */
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "lfd/lfd.h"
#include "lfd/lfd_bullet.h"

#define TRY(call)                                                     \
  do {                                                                \
    lfd_status try_status_ = (call);                                  \
    if (try_status_ != LFD_OK) {                                      \
      std::fprintf(stderr, "bullet_host: %s failed: %s: %s\n", #call, \
                   lfd_status_name(try_status_), lfd_last_error());   \
      goto fail;                                                      \
    }                                                                 \
  } while (0)

namespace {

constexpr float kRadius = 0.05f;    // the ball, 1 kg
constexpr float kForce = 5.0f;      // N per unit of action
constexpr float kTimestep = 0.01f;  // s per stepSimulation call
constexpr int kSubsteps = 2;        // calls per step of the host's loop

// What lfd sees of the world: collision object 0 is the ground, 1 the ball.
const char kMapping[] =
    "timestep 0.01\n"
    "substeps 2                          # 0.02 s per step, as the host's loop\n"
    "horizon 150\n"
    "goal target uniform 0.3 0.6 -0.3 0.3  # x and y, drawn at each env reset\n"
    "obs obj:1 pos.x ball_x\n"
    "obs obj:1 pos.y ball_y\n"
    "obs obj:1 vel.x ball_vx\n"
    "obs obj:1 vel.y ball_vy\n"
    "obs goal:target target\n"
    "action obj:1 force x 5\n"
    "action obj:1 force y 5\n"
    "reward distance obj:1 goal:target 1 xy\n"
    "reward ctrl 0.01\n"
    "success obj:1 goal:target 0.05 xy\n"
    "success_hold 5                      # held for 5 steps running\n"
    "reset_noise obj:1 pos 0.1 xy        # start near the origin\n"
    "reset_noise obj:1 vel 0.2 xy\n";

// The host's world.
struct World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btStaticPlaneShape plane{btVector3(0, 0, 1), 0};
  btSphereShape sphere{kRadius};
  btRigidBody* ground = nullptr;
  btRigidBody* ball = nullptr;

  World() {
    world.setGravity(btVector3(0, 0, -9.81f));
    ground = new btRigidBody(0.0f, nullptr, &plane);
    btVector3 inertia;
    sphere.calculateLocalInertia(1.0f, inertia);
    ball = new btRigidBody(1.0f, nullptr, &sphere, inertia);
    ball->setDamping(0.5f, 0.5f);
    ball->setFriction(0.5f);
    world.addRigidBody(ground);
    world.addRigidBody(ball);
    place(0, 0);
  }
  ~World() {
    world.removeRigidBody(ball);
    world.removeRigidBody(ground);
    delete ball;
    delete ground;
  }
  void place(float x, float y) {
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(x, y, kRadius));
    ball->setWorldTransform(t);
    ball->setLinearVelocity(btVector3(0, 0, 0));
    ball->setAngularVelocity(btVector3(0, 0, 0));
    ball->clearForces();
    ball->activate(true);
  }
  // One step of the host's loop: its action as forces, then its physics.
  void step(const float* act) {
    for (int k = 0; k < kSubsteps; ++k) {
      ball->applyCentralForce(btVector3(kForce * act[0], kForce * act[1], 0));
      ball->activate();  // Bullet does not move a sleeping body
      world.stepSimulation(kTimestep, 0, kTimestep);
    }
  }
};

unsigned g_rng = 7;
double uniform(double lo, double hi) {
  g_rng = g_rng * 1664525u + 1013904223u;
  return lo + (hi - lo) * (static_cast<double>(g_rng >> 8) / 16777216.0);
}

float clip(double u) { return static_cast<float>(u > 1 ? 1 : (u < -1 ? -1 : u)); }

// The host's controller: PD towards the target, with noise `sigma` on the command.
void host_controller(const btRigidBody* ball, const double* target, double sigma, float* act) {
  const btVector3& p = ball->getWorldTransform().getOrigin();
  const btVector3& v = ball->getLinearVelocity();
  act[0] = clip(3.0 * (target[0] - p.x()) - 1.2 * v.x() + sigma * uniform(-1, 1));
  act[1] = clip(3.0 * (target[1] - p.y()) - 1.2 * v.y() + sigma * uniform(-1, 1));
}

}  // namespace

int main(int argc, char** argv) {
  int episodes = 40, steps = 3000, exit_code = 1;
  lfd_dataset* ds = nullptr;
  lfd_bullet_recorder* rec = nullptr;
  lfd_learner* bc = nullptr;
  lfd_policy* policy = nullptr;
  lfd_env* env = nullptr;
  lfd_config* cfg = nullptr;
  lfd_eval_result learned = LFD_EVAL_RESULT_INIT;
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  float low[2] = {0, 0}, high[2] = {0, 0};
  World* w = nullptr;

  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--episodes") == 0 && i + 1 < argc) {
      episodes = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
      steps = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: bullet_host [--episodes N] [--steps N]\n");
      return 64;
    }
  }

  /* 1. The host's world. */
  w = new World;

  /* 2. Demonstrations from the host's own loop: noisy PD from random starts to random
        targets, each target told to the recorder. */
  TRY(lfd_dataset_create(6, 2, &ds));
  TRY(lfd_bullet_recorder_create(&w->world, kMapping, nullptr, ds, &rec));
  for (int e = 0; e < episodes; ++e) {
    const double target[2] = {uniform(0.3, 0.6), uniform(-0.3, 0.3)};
    uint32_t flags = 0;
    w->place(static_cast<float>(uniform(-0.1, 0.1)), static_cast<float>(uniform(-0.1, 0.1)));
    TRY(lfd_bullet_recorder_set_goal(rec, "target", target, 2));
    TRY(lfd_bullet_recorder_begin(rec, 0));
    while (!(flags & (LFD_END_TERMINATED | LFD_END_TRUNCATED))) {
      float act[2];
      host_controller(w->ball, target, 0.3, act);
      w->step(act); /* the host applies the action and steps its own world */
      TRY(lfd_bullet_recorder_step(rec, act, nullptr, &flags));
    }
  }
  TRY(lfd_dataset_info(ds, &info));
  TRY(lfd_dataset_action_bounds(ds, low, high));
  std::printf(
      "recorded %llu episodes, %llu steps from the host's loop (success %.0f%%); "
      "action bounds [%g, %g] from the mapping\n",
      static_cast<unsigned long long>(info.episodes), static_cast<unsigned long long>(info.steps),
      100.0 * info.success_rate, static_cast<double>(low[0]), static_cast<double>(high[0]));

  /* 3. Behavior cloning, squashed into the dataset's bounds. */
  TRY(lfd_config_create(&cfg));
  TRY(lfd_config_parse(cfg, "hidden=64,64;seed=1;squash=tanh"));
  TRY(lfd_learner_create("bc", cfg, &bc));
  TRY(lfd_learner_add_demonstrations(bc, ds));
  TRY(lfd_learner_train(bc, static_cast<uint64_t>(steps), nullptr, nullptr));
  TRY(lfd_learner_export_policy(bc, &policy));

  /* 4. The policy on the host's own world, through an attached env with the same
        mapping: starts and targets drawn from each episode's seed. */
  TRY(lfd_bullet_env_attach(&w->world, kMapping, nullptr, &env));
  TRY(lfd_evaluate(policy, env, 20, 100, &learned));
  std::printf("learned policy on the attached world: success %.0f%%, return %.1f\n",
              100.0 * learned.success_rate, learned.mean_return);
  {
    /* The host picks the target itself and runs the policy step by step. */
    const double mine[2] = {0.45, -0.1};
    float obs[6], act[2], reward = 0;
    uint32_t flags = 0;
    int t = 0;
    TRY(lfd_env_reset(env, 1, obs));
    TRY(lfd_bullet_env_set_goal(env, "target", mine, 2, obs));
    while (flags == 0) {
      TRY(lfd_policy_act(policy, obs, act));
      TRY(lfd_env_step(env, act, obs, &reward, &flags));
      ++t;
    }
    std::printf("host's own target (%.2f, %.2f): %s after %d steps, ball at (%.2f, %.2f)\n",
                mine[0], mine[1], (flags & LFD_END_SUCCESS) ? "reached and held" : "missed", t,
                static_cast<double>(obs[0]), static_cast<double>(obs[1]));
  }
  TRY(lfd_env_destroy(env));
  env = nullptr;
  /* The world is still the host's. */
  w->place(0, 0);
  for (int i = 0; i < 100; ++i) w->world.stepSimulation(kTimestep, 0, kTimestep);
  std::printf(
      "host stepped its world again after the env was destroyed: %d objects, ball z "
      "= %.3f m\n",
      w->world.getNumCollisionObjects(),
      static_cast<double>(w->ball->getWorldTransform().getOrigin().z()));
  exit_code = learned.success_rate >= 0.5 ? 0 : 3;

fail:
  lfd_env_destroy(env);
  lfd_policy_destroy(policy);
  lfd_learner_destroy(bc);
  lfd_config_destroy(cfg);
  lfd_bullet_recorder_destroy(rec);
  lfd_dataset_destroy(ds);
  delete w;
  return exit_code;
}
