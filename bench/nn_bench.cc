// lfd::nn training-step and inference benchmark, the lfd side of
// bench/run_nn_bench.sh (bench/torch_nn_peer.py is the PyTorch side).
// Single thread. Prints one JSON object per case on stdout:
//   {"impl":"lfd","case":"a","steps_per_s":...,"steps_per_cpu_s":...}
//   {"impl":"lfd","case":"infer1","ns_per_call":...,"cpu_ns_per_call":...}
// A training step is forward + MSE loss + backward + Adam step, on a fixed
// batch (the data never changes, so only the network's work is measured).
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/rng.h"
#include "nn/adam.h"
#include "nn/kernels.h"
#include "nn/losses.h"
#include "nn/mlp.h"

namespace {

using Clock = std::chrono::steady_clock;
using lfd::nn::Matrix;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Matrix random_matrix(Eigen::Index r, Eigen::Index c, lfd::Rng& rng) {
  Matrix m(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) m(i, j) = static_cast<float>(rng.uniform(-1.0, 1.0));
  return m;
}

struct Case {
  const char* name;
  uint32_t width;
  Eigen::Index batch;
};

double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Calls per second, by wall clock and by this thread's CPU time. Each is the
// best of `reps` runs of at least `min_s` wall seconds: the best run is the one
// least disturbed by other work on the machine, and CPU time does not count
// the time this thread spent descheduled.
struct Rate {
  double wall = 0.0, cpu = 0.0;
};

template <typename F>
Rate best_rate(F&& step, int reps, double min_s) {
  Rate best;
  for (int r = 0; r < reps; ++r) {
    long n = 0;
    const auto t0 = Clock::now();
    const double c0 = thread_cpu_seconds();
    double el = 0;
    do {
      for (int k = 0; k < 16; ++k) step();
      n += 16;
      el = seconds_since(t0);
    } while (el < min_s);
    const double cpu = thread_cpu_seconds() - c0;
    best.wall = std::max(best.wall, static_cast<double>(n) / el);
    best.cpu = std::max(best.cpu, static_cast<double>(n) / cpu);
  }
  return best;
}

void bench_train(const Case& c, int reps, double min_s, const char* act_name,
                 lfd::Activation act) {
  lfd::Rng rng(1);
  lfd::nn::MlpSpec s;
  s.input_dim = 11;
  s.hidden = {c.width, c.width};
  s.output_dim = 3;
  s.activation = act;
  lfd::nn::Mlp net(s, rng);
  const Matrix x = random_matrix(11, c.batch, rng);
  const Matrix y = random_matrix(3, c.batch, rng);
  lfd::nn::Adam::Options o;
  o.lr = 3e-4f;
  lfd::nn::Adam adam(net.num_params(), o);
  Matrix grad;
  float loss = 0.0f;
  auto step = [&] {
    net.zero_grad();
    loss = lfd::nn::mse_loss(net.forward(x), y, nullptr, &grad);
    net.backward(grad);
    adam.step(net.params(), net.grads());
  };
  for (int i = 0; i < 50; ++i) step();  // warm up caches and buffers
  const Rate rate = best_rate(step, reps, min_s);
  std::printf("{\"impl\":\"lfd\",\"isa\":\"%s\",\"case\":\"%s\",\"net\":\"11-%u-%u-3\","
              "\"activation\":\"%s\",\"batch\":%ld,\"params\":%zu,\"steps_per_s\":%.2f,"
              "\"steps_per_cpu_s\":%.2f,\"final_loss\":%.6g}\n",
              lfd::nn::internal::kernels().isa, c.name, c.width, c.width, act_name,
              static_cast<long>(c.batch), net.num_params(), rate.wall, rate.cpu,
              static_cast<double>(loss));
}

void bench_infer(int reps, double min_s) {
  lfd::Rng rng(2);
  lfd::nn::MlpSpec s;
  s.input_dim = 11;
  s.hidden = {64, 64};
  s.output_dim = 3;
  const lfd::nn::Mlp net(s, rng);
  const Matrix xs = random_matrix(11, 8, rng);
  std::vector<float> scratch(net.scratch_size());
  float y[3];
  float sink = 0.0f;
  int k = 0;
  auto call = [&] {
    net.infer(xs.col(k).data(), y, scratch.data());
    sink += y[0];
    k = (k + 1) & 7;
  };
  for (int i = 0; i < 1000; ++i) call();
  const Rate rate = best_rate(call, reps, min_s);
  std::printf("{\"impl\":\"lfd\",\"isa\":\"%s\",\"case\":\"infer1\",\"net\":\"11-64-64-3\","
              "\"batch\":1,\"ns_per_call\":%.2f,\"cpu_ns_per_call\":%.2f,\"sink\":%g}\n",
              lfd::nn::internal::kernels().isa, 1e9 / rate.wall, 1e9 / rate.cpu,
              static_cast<double>(sink));
}

}  // namespace

int main(int argc, char** argv) {
  // --quick: short runs (smoke test); default: 5 repetitions of >= 1 s.
  // --isa=generic|avx2|avx512: force a kernel variant (default: the best this CPU has).
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      quick = true;
    } else if (a.rfind("--isa=", 0) == 0) {
      if (!lfd::nn::internal::select_kernels(a.c_str() + 6)) {
        std::fprintf(stderr, "nn_bench: kernel variant %s is not available here\n", a.c_str() + 6);
        return 2;
      }
    } else {
      std::fprintf(stderr, "usage: nn_bench [--quick] [--isa=generic|avx2|avx512]\n");
      return 2;
    }
  }
  const int reps = quick ? 1 : 5;
  const double min_s = quick ? 0.1 : 1.0;
  bench_train({"a", 256, 256}, reps, min_s, "tanh", lfd::Activation::kTanh);
  bench_train({"b", 64, 64}, reps, min_s, "tanh", lfd::Activation::kTanh);
  bench_infer(reps, min_s);
  return 0;
}
