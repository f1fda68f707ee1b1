#!/usr/bin/python3
"""PyTorch side of bench/run_nn_bench.sh: the same networks, batches, loss and
Adam as bench/nn_bench.cc, single thread. Prints one JSON object per line.

Run with Debian's /usr/bin/python3 (python3-torch). The BLAS actually loaded
is read from /proc/self/maps after a matmul and printed as {"case":"env",...}.
"""
import json
import os
import platform
import re
import sys
import time

import torch


def blas_in_use():
    libs = set()
    with open("/proc/self/maps") as f:
        for line in f:
            path = line.split()[-1] if len(line.split()) >= 6 else ""
            name = os.path.basename(path)
            if "blas" in name or "lapack" in name or "mkl" in name:
                libs.add(os.path.realpath(path))
    return sorted(libs)


def best_rate(step, reps, min_s):
    """Calls per second by wall clock and by this thread's CPU time, each the
    best of `reps` runs of >= min_s wall seconds (as bench/nn_bench.cc)."""
    wall = cpu = 0.0
    for _ in range(reps):
        n = 0
        t0 = time.perf_counter()
        c0 = time.thread_time()
        while True:
            for _ in range(16):
                step()
            n += 16
            el = time.perf_counter() - t0
            if el >= min_s:
                break
        c = time.thread_time() - c0
        wall = max(wall, n / el)
        cpu = max(cpu, n / c)
    return wall, cpu


def make_net(width, act):
    a = torch.nn.Tanh if act == "tanh" else torch.nn.ReLU
    return torch.nn.Sequential(torch.nn.Linear(11, width), a(), torch.nn.Linear(width, width),
                               a(), torch.nn.Linear(width, 3))


def bench_train(name, width, batch, reps, min_s, foreach):
    torch.manual_seed(1)
    net = make_net(width, "tanh")
    x = torch.rand(batch, 11) * 2 - 1
    y = torch.rand(batch, 3) * 2 - 1
    opt = torch.optim.Adam(net.parameters(), lr=3e-4, foreach=foreach)
    mse = torch.nn.functional.mse_loss
    last = [0.0]

    def step():
        opt.zero_grad(set_to_none=True)
        loss = mse(net(x), y)
        loss.backward()
        opt.step()
        last[0] = loss

    for _ in range(50):
        step()
    wall, cpu = best_rate(step, reps, min_s)
    nparams = sum(p.numel() for p in net.parameters())
    print(json.dumps({"impl": "torch", "case": name, "net": f"11-{width}-{width}-3",
                      "activation": "tanh", "batch": batch, "params": nparams,
                      "adam_foreach": foreach, "steps_per_s": round(wall, 2),
                      "steps_per_cpu_s": round(cpu, 2),
                      "final_loss": float(last[0])}), flush=True)


def bench_infer(reps, min_s):
    torch.manual_seed(2)
    net = make_net(64, "tanh")
    xs = [torch.rand(1, 11) * 2 - 1 for _ in range(8)]
    k = [0]

    def call():
        with torch.no_grad():
            net(xs[k[0]])
        k[0] = (k[0] + 1) & 7

    for _ in range(1000):
        call()
    wall, cpu = best_rate(call, reps, min_s)
    print(json.dumps({"impl": "torch", "case": "infer1", "net": "11-64-64-3", "batch": 1,
                      "ns_per_call": round(1e9 / wall, 2), "cpu_ns_per_call": round(1e9 / cpu, 2)}),
          flush=True)


def main():
    quick = "--quick" in sys.argv
    reps, min_s = (1, 0.1) if quick else (5, 1.0)
    torch.set_num_threads(1)
    torch.set_num_interop_threads(1)
    # A matmul loads the BLAS; check a few entries against a plain reduction so
    # that a misconfigured BLAS (e.g. a wrong OPENBLAS_CORETYPE) is caught.
    a = torch.rand(256, 256)
    b = a @ a
    for i, j in ((0, 0), (17, 200), (255, 3), (128, 128)):
        ref = (a[i].double() * a[:, j].double()).sum()
        if abs(float(b[i, j]) - float(ref)) > 1e-3 * abs(float(ref)):
            sys.exit(f"torch matmul is wrong at ({i},{j}): {float(b[i, j])} vs {float(ref)}")
    # BLAS_INFO / LAPACK_INFO of the torch build ("generic" = libblas.so.3, i.e.
    # whatever update-alternatives selects; blas_libs says which it is).
    pattern = r"(BLAS_INFO|LAPACK_INFO|PERF_WITH_AVX\d*)=([^,\s]+)"
    blas_info = ["=".join(kv) for kv in re.findall(pattern, torch.__config__.show())]
    print(json.dumps({"impl": "torch", "case": "env", "torch": torch.__version__,
                      "python": platform.python_version(), "threads": torch.get_num_threads(),
                      "blas_libs": blas_in_use(), "config_blas": blas_info,
                      "matmul_check": "ok",
                      "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE"),
                      "OPENBLAS_L2_SIZE": os.environ.get("OPENBLAS_L2_SIZE")}), flush=True)
    # The peer runs at its best: Adam's for-loop and foreach variants, both reported.
    for foreach in (False, True):
        bench_train("a", 256, 256, reps, min_s, foreach)
        bench_train("b", 64, 64, reps, min_s, foreach)
    bench_infer(reps, min_s)


if __name__ == "__main__":
    main()
