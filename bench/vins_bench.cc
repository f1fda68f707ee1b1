// One cell of the VINS results (docs/results/vins.md): trains the `vins`
// learner on one demonstration file with one seed and evaluates, on the same
// evaluation episodes, the variants of the paper's Tables 1 and 2:
//   bc            the internal BC policy VINS starts from (Table 1's BC)
//   vins          VINS (candidates around the BC action, learned model)
//   no_bc         VINS without BC (candidates around 0, option "zero")
//   oracle        VINS with the oracle model (the env's set_state + step)
//   oracle_no_bc  the oracle model without BC
//   no_ns         VINS without negative sampling (retrained with mu = 0)
// Without BC, the candidates cover the whole action box (alpha
// --no-bc-alpha, default 1): around 0 with the BC variant's small alpha they
// could hardly move. For the sweep (bench/run_vins_sweep.sh), --eval-at
// evaluates `vins` after several numbers of VINS steps of one run, and
// --alphas / --ks evaluate it with several acting settings (neither needs
// retraining); the other variants use the last --eval-at, alpha and k.
// Prints one JSON line per evaluation on stdout. Links the internal
// libraries: the oracle needs the env object, which no snapshot can carry.
// Adapter tasks need LFD_ADAPTER_PATH. The oracle tries every candidate in
// the simulator (k env steps per action), so its variants can be evaluated
// on fewer episodes (--oracle-episodes, default --episodes): the first N of
// the same evaluation episodes.
//
//   vins_bench --env SPEC --demos FILE [--seed N] [--episodes N]
//              [--eval-seed N] [--variants a,b,...] [--eval-at N,N,...]
//              [--alphas x,y,...] [--ks N,N,...] [--no-bc-alpha X]
//              [--oracle-episodes N]
//              [--config key=value]...
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "data/dataset_io.h"
#include "env/env.h"
#include "eval/evaluate.h"
#include "learners/vins/vins.h"
#include "learners/vins/vins_oracle.h"
#include "policy/policy.h"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Args {
  std::string env, demos, variants = "bc,vins,no_bc,no_ns";
  uint64_t seed = 0, eval_seed = 1000000;
  uint32_t episodes = 500, oracle_episodes = 0;
  std::vector<double> eval_at, alphas, ks;
  double no_bc_alpha = 1.0;
  lfd::Config config;
};

std::vector<double> numbers(const std::string& v) {
  std::vector<double> out;
  size_t at = 0;
  while (at <= v.size()) {
    const size_t comma = std::min(v.find(',', at), v.size());
    if (comma > at) out.push_back(std::strtod(v.substr(at, comma - at).c_str(), nullptr));
    at = comma + 1;
  }
  return out;
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "vins_bench: %s\nusage: vins_bench --env SPEC --demos FILE [--seed N] "
               "[--episodes N] [--eval-seed N] [--variants a,b,...] [--config key=value]...\n",
               why);
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) usage(("missing value after " + k).c_str());
    const std::string v = argv[++i];
    if (k == "--env") {
      a.env = v;
    } else if (k == "--demos") {
      a.demos = v;
    } else if (k == "--seed") {
      a.seed = std::strtoull(v.c_str(), nullptr, 10);
    } else if (k == "--episodes") {
      a.episodes = static_cast<uint32_t>(std::strtoul(v.c_str(), nullptr, 10));
    } else if (k == "--eval-seed") {
      a.eval_seed = std::strtoull(v.c_str(), nullptr, 10);
    } else if (k == "--variants") {
      a.variants = v;
    } else if (k == "--eval-at") {
      a.eval_at = numbers(v);
    } else if (k == "--alphas") {
      a.alphas = numbers(v);
    } else if (k == "--ks") {
      a.ks = numbers(v);
    } else if (k == "--oracle-episodes") {
      a.oracle_episodes = static_cast<uint32_t>(std::strtoul(v.c_str(), nullptr, 10));
    } else if (k == "--no-bc-alpha") {
      a.no_bc_alpha = std::strtod(v.c_str(), nullptr);
    } else if (k == "--config") {
      const size_t eq = v.find('=');
      if (eq == std::string::npos) usage(("--config needs key=value, got " + v).c_str());
      a.config[v.substr(0, eq)] = v.substr(eq + 1);
    } else {
      usage(("unknown option " + k).c_str());
    }
  }
  if (a.env.empty() || a.demos.empty()) usage("--env and --demos are required");
  if (a.episodes == 0) usage("--episodes must be positive");
  if (a.oracle_episodes == 0) a.oracle_episodes = a.episodes;
  // Unset lists follow the learner's resolved config (its defaults).
  const lfd::VinsLearner probe(a.config);
  if (a.eval_at.empty())
    a.eval_at = {static_cast<double>(probe.default_budget() - probe.bc().default_budget())};
  if (a.alphas.empty()) a.alphas = {probe.shoot_params().alpha};
  if (a.ks.empty()) a.ks = {static_cast<double>(probe.shoot_params().k)};
  std::sort(a.eval_at.begin(), a.eval_at.end());
  return a;
}

bool wants(const std::string& list, const char* name) {
  return ("," + list + ",").find("," + std::string(name) + ",") != std::string::npos;
}

// Trains BC to its end (the learner's own `steps` set to 0, so train()
// stops there); VINS steps are then taken by train_value_model, so one run
// can be evaluated at several step counts.
std::unique_ptr<lfd::VinsLearner> start(const Args& a, const lfd::Dataset& ds, double mu) {
  lfd::Config cfg = a.config;
  cfg["seed"] = std::to_string(a.seed);
  cfg["steps"] = "0";
  if (mu >= 0) cfg["mu"] = std::to_string(mu);
  auto l = std::make_unique<lfd::VinsLearner>(cfg);
  l->add_demonstrations(ds);
  l->train(0, nullptr, nullptr);
  l->ensure_prepared();
  return l;
}

lfd::PolicySnapshot acting(lfd::PolicySnapshot s, bool zero, double alpha, double k) {
  s.procedure_params["option"] = zero ? 1 : 0;
  s.procedure_params["alpha"] = alpha;
  s.procedure_params["k"] = k;
  return s;
}

struct Result {
  uint32_t episodes = 0, successes = 0;
  double mean_return = 0;
};

Result eval_policy(const lfd::PolicySnapshot& snap, lfd::Env& env, const Args& a) {
  const lfd::Policy p(snap);
  const lfd::EvalResult r = lfd::evaluate(p, env, a.episodes, a.eval_seed);
  Result out;
  out.episodes = r.episodes;
  out.successes = static_cast<uint32_t>(r.success_rate * r.episodes + 0.5);
  out.mean_return = r.mean_return;
  return out;
}

// The evaluation protocol of eval/evaluate.h (episode i reset with
// eval_seed + i), acting through the oracle model.
Result eval_oracle(const lfd::VinsLearner& l, lfd::Env& env, const Args& a, bool zero) {
  const lfd::Policy bc(l.bc().export_policy());
  lfd::VinsShootParams p = l.shoot_params();
  p.zero_base = zero;
  p.alpha = static_cast<float>(zero ? a.no_bc_alpha : a.alphas.back());
  p.k = static_cast<uint32_t>(a.ks.back());
  const uint32_t od = env.spec().obs_dim, ad = env.spec().act_space.dim;
  std::vector<float> obs(od), base(ad), act(ad);
  Result out;
  double total = 0;
  for (uint32_t e = 0; e < a.oracle_episodes; ++e) {
    lfd::Rng rng(a.eval_seed + e);
    env.reset(a.eval_seed + e, obs.data());
    double ret = 0;
    uint32_t flags = 0;
    for (uint32_t t = 0; t < lfd::kDefaultEvalStepLimit && !flags; ++t) {
      bc.act(obs.data(), base.data());
      lfd::vins_shoot_oracle(p, l.acting_value(), env, obs.data(), base.data(), act.data(), rng);
      const lfd::StepResult r = env.step(act.data(), obs.data());
      ret += r.reward;
      flags = r.end_flags;
    }
    out.successes += (flags & LFD_END_SUCCESS) ? 1 : 0;
    total += ret;
  }
  out.episodes = a.oracle_episodes;
  out.mean_return = total / a.oracle_episodes;
  return out;
}

struct Where {
  uint64_t steps = 0;
  double alpha = 0, k = 0, train_seconds = 0;
};

void print(const Args& a, const char* variant, const Where& w, const Result& r, double eval_s) {
  std::printf(
      "{\"env\":\"%s\",\"demos\":\"%s\",\"seed\":%llu,\"variant\":\"%s\",\"steps\":%llu,"
      "\"alpha\":%g,\"k\":%g,\"episodes\":%u,\"successes\":%u,\"success\":%.4f,"
      "\"mean_return\":%.3f,\"train_seconds\":%.1f,\"eval_seconds\":%.1f}\n",
      a.env.c_str(), a.demos.c_str(), static_cast<unsigned long long>(a.seed), variant,
      static_cast<unsigned long long>(w.steps), w.alpha, w.k, r.episodes, r.successes,
      static_cast<double>(r.successes) / r.episodes, r.mean_return, w.train_seconds, eval_s);
  std::fflush(stdout);
}

int run(const Args& a) {
  const lfd::Dataset ds = lfd::load_dataset(a.demos);
  auto env = lfd::make_env(a.env, lfd::Config());
  auto t0 = Clock::now();
  auto l = start(a, ds, -1);
  const double bc_s = since(t0);
  auto timed = [&](const char* name, const Where& w, auto&& f) {
    if (!wants(a.variants, name)) return;
    const auto e0 = Clock::now();
    const Result r = f();
    print(a, name, w, r, since(e0));
  };
  timed("bc", Where{0, 0, 0, bc_s}, [&] { return eval_policy(l->bc().export_policy(), *env, a); });
  uint64_t done = 0;
  double train_s = bc_s;
  Where last;
  lfd::PolicySnapshot snap;
  for (double target : a.eval_at) {
    const auto s0 = Clock::now();
    l->train_value_model(static_cast<uint64_t>(target) - done, true);
    done = static_cast<uint64_t>(target);
    train_s += since(s0);
    snap = l->export_policy();
    for (double alpha : a.alphas)
      for (double k : a.ks) {
        last = Where{done, alpha, k, train_s};
        timed("vins", last, [&] { return eval_policy(acting(snap, false, alpha, k), *env, a); });
      }
  }
  Where nb = last;
  nb.alpha = a.no_bc_alpha;
  timed("no_bc", nb, [&] { return eval_policy(acting(snap, true, nb.alpha, nb.k), *env, a); });
  timed("oracle", last, [&] { return eval_oracle(*l, *env, a, false); });
  timed("oracle_no_bc", nb, [&] { return eval_oracle(*l, *env, a, true); });
  if (wants(a.variants, "no_ns")) {
    t0 = Clock::now();
    auto l0 = start(a, ds, 0.0);
    l0->train_value_model(done, true);
    Where w = last;
    w.train_seconds = since(t0);
    const lfd::PolicySnapshot s0 = l0->export_policy();
    timed("no_ns", w, [&] { return eval_policy(acting(s0, false, w.alpha, w.k), *env, a); });
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const lfd::Error& e) {
    std::fprintf(stderr, "vins_bench: error %d: %s\n", static_cast<int>(e.code()), e.what());
    return 1;
  }
}
