#!/usr/bin/python3
"""PyTorch side of bench/run_sprinql_perf.sh: the SPRINQL update of
sdk/learners/sprinql (critic with v0, the weighted chi^2 term, the reward
regularizer and CQL; the SAC actor; Polyak targets) at the paper's sizes,
single thread, as bench/sprinql_update_bench.cc runs it. Prints one JSON line
per case.
"""
import json
import math
import sys
import time

import torch
from torch import nn

torch.set_num_threads(1)
OBS, ACT, LEVELS, BATCH, HIDDEN = 11, 3, 3, 256, 256
GAMMA, ALPHA, TAU = 0.99, 0.01, 0.005


def mlp(i, o):
    return nn.Sequential(nn.Linear(i, HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, HIDDEN), nn.ReLU(),
                         nn.Linear(HIDDEN, o))


class Actor(nn.Module):
    def __init__(self):
        super().__init__()
        self.net = mlp(OBS, 2 * ACT)

    def forward(self, s):
        out = self.net(s)
        mean, x = out[:, :ACT], out[:, ACT:]
        log_std = -5 + 3.5 * (torch.tanh(x) + 1)
        return mean, log_std

    def rsample(self, s):
        mean, log_std = self(s)
        eps = torch.randn_like(mean)
        u = mean + log_std.exp() * eps
        a = torch.tanh(u)
        lp = (-0.5 * eps.pow(2) - log_std - 0.5 * math.log(2 * math.pi)).sum(1)
        lp = lp - (2 * (math.log(2) - u - nn.functional.softplus(-2 * u))).sum(1)
        return a, lp


def main(cql_samples, seconds, reps):
    torch.manual_seed(1)
    actor = Actor()
    qs = [mlp(OBS + ACT, 1) for _ in range(2)]
    targets = [mlp(OBS + ACT, 1) for _ in range(2)]
    for q, t in zip(qs, targets):
        t.load_state_dict(q.state_dict())
    critic_opt = torch.optim.Adam([p for q in qs for p in q.parameters()], lr=3e-4,
                                  weight_decay=1e-3)
    actor_opt = torch.optim.Adam(actor.parameters(), lr=3e-4, weight_decay=1e-3)
    n = LEVELS * BATCH
    s, s2 = torch.randn(n, OBS), torch.randn(n, OBS)
    a = torch.rand(n, ACT) * 2 - 1
    notdone = torch.ones(n)
    w = torch.rand(n) + 0.5
    rbar = torch.rand(n) + 0.5

    def step():
        with torch.no_grad():
            a2, lp2 = actor.rsample(s2)
            x2 = torch.cat([s2, a2], 1)
            qt = torch.min(targets[0](x2), targets[1](x2)).squeeze(1)
            y = GAMMA * notdone * torch.clamp(qt - ALPHA * lp2, -100, 100)
            av, lpv = actor.rsample(s)
            parts = [torch.cat([s, a], 1), torch.cat([s, av], 1)]
            if cql_samples:
                srep = s.repeat(cql_samples, 1)
                au = torch.rand(n * cql_samples, ACT) * 2 - 1
                ap, lpp = actor.rsample(srep)
                parts += [torch.cat([srep, au], 1), torch.cat([srep, ap], 1)]
        x = torch.cat(parts, 0)
        outs = [q(x).squeeze(1) for q in qs]
        v = torch.min(outs[0][n:2 * n], outs[1][n:2 * n]) - ALPHA * lpv
        loss = (1 - GAMMA) * v.mean()
        for o in outs:
            pred = o[:n] - y
            loss = loss + 0.5 * (-w * pred + 0.5 * pred.pow(2)).mean()
            loss = loss + 0.5 * (pred - rbar).pow(2).mean()
            if cql_samples:
                u = o[2 * n:2 * n + n * cql_samples].view(cql_samples, n) + ALPHA * ACT * math.log(2)
                p = o[2 * n + n * cql_samples:].view(cql_samples, n) - ALPHA * lpp.view(cql_samples, n)
                lse = ALPHA * torch.logsumexp(torch.cat([u, p], 0) / ALPHA, 0)
                loss = loss + 0.5 * (lse.mean() - o[:n].mean())
        critic_opt.zero_grad()
        loss.backward()
        critic_opt.step()
        at, lpt = actor.rsample(s)
        xa = torch.cat([s, at], 1)
        qa = torch.min(qs[0](xa), qs[1](xa)).squeeze(1)
        aloss = (ALPHA * lpt - qa).mean()
        actor_opt.zero_grad()
        aloss.backward()
        actor_opt.step()
        with torch.no_grad():
            for q, t in zip(qs, targets):
                for pq, pt in zip(q.parameters(), t.parameters()):
                    pt.mul_(1 - TAU).add_(TAU * pq)

    for _ in range(3):
        step()
    best_wall = best_cpu = 0.0
    for _ in range(reps):
        k = 0
        t0, c0 = time.perf_counter(), time.thread_time()
        while time.perf_counter() - t0 < seconds:
            for _ in range(5):
                step()
            k += 5
        best_wall = max(best_wall, k / (time.perf_counter() - t0))
        best_cpu = max(best_cpu, k / (time.thread_time() - c0))
    print(json.dumps({"impl": "torch", "torch": torch.__version__, "cql_samples": cql_samples,
                      "updates_per_s": round(best_wall, 3), "updates_per_cpu_s": round(best_cpu, 3)}))


if __name__ == "__main__":
    args = dict(zip(sys.argv[1::2], sys.argv[2::2]))
    main(int(args.get("--cql", 25)), float(args.get("--seconds", 3)), int(args.get("--reps", 3)))
