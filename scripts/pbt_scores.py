#!/usr/bin/env python3
"""Population-based training on the gamma benchmark, scored two ways (docs/gamma-benchmark.md).

    scripts/pbt_scores.py [RUNS] [RESULTS]   (default runs/gamma-benchmark/cheap, docs/results/gamma-benchmark/cheap)

Reads every variant's pbt/seed<N>/members/member<M>/episodes.csv (and pbt-warm's) and the report's
landscape.csv (RESULTS, written by `gammarl report`), and writes RESULTS/pbt_scores.csv and a
table on stdout:

- per run: every member's final (mean return of its last 10% of episodes, rounded, at least
  1: the report's final), normalised by its variant's worst and best fixed gamma (the report's
  normalisation), pooled over variants, seeds and members: a member is a run the user paid for;
- the population's result per seed: the member with the best last round (pbt/seed<N>, what
  the report scores as the strategy pbt), for the same table;
- the grid search it replaces, per seed, chosen after the fact on the same finals: the best
  of the 7 fixed gammas (7 runs per seed) and the best of {0.5, 0.85, 0.97, 0.995} (4 runs,
  PBT's cost).

IQM = mean of the middle values after cutting n // 4 from each end (gammarl's); 95% intervals
by a stratified bootstrap over variants (2000 resamples, numpy's generator seeded 2021: the
same method as `gammarl report`, another random stream).
"""
import csv
import os
import sys

import numpy as np

RUNS = sys.argv[1] if len(sys.argv) > 1 else "runs/gamma-benchmark/cheap"
RESULTS = sys.argv[2] if len(sys.argv) > 2 else "docs/results/gamma-benchmark/cheap"
GRID = ["0.5", "0.75", "0.85", "0.93", "0.97", "0.99", "0.995"]
GRID4 = ["0.5", "0.85", "0.97", "0.995"]


def final(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    values = [float(r["return"]) for r in rows]
    # gammarl rounds half away from zero (std::round); Python's round() is to even.
    n = max(1, int(np.floor(0.1 * len(values) + 0.5)))
    return sum(values[-n:]) / n


def iqm(values):
    v = np.sort(np.asarray(values, dtype=float))
    cut = len(v) // 4
    return float(v[cut:len(v) - cut].mean())


def bootstrap(groups, resamples=2000, seed=2021):
    rng = np.random.default_rng(seed)
    stats = []
    for _ in range(resamples):
        pooled = []
        for g in groups:
            g = np.asarray(g)
            pooled.extend(g[rng.integers(0, len(g), len(g))])
        stats.append(iqm(pooled))
    return float(np.percentile(stats, 2.5)), float(np.percentile(stats, 97.5))


landscape = {}
with open(os.path.join(RESULTS, "landscape.csv")) as f:
    for r in csv.DictReader(f):
        landscape.setdefault(r["variant"], {})[r["gamma"]] = float(r["mean"])

rows, members, results, grid7, grid4 = [], {}, {}, {}, {}
STRATEGIES = ["pbt", "pbt-warm"]  # every population strategy the sweeps have
for variant in sorted(os.listdir(RUNS)):
    if variant not in landscape:
        continue
    means = landscape[variant]
    worst, best = min(means.values()), max(means.values())
    norm = lambda x: (x - worst) / (best - worst)
    for strategy in STRATEGIES:
        pbt = os.path.join(RUNS, variant, strategy)
        if not os.path.isdir(pbt):
            continue
        for seed_dir in sorted(os.listdir(pbt)):
            seed = seed_dir[len("seed"):]
            folder = os.path.join(pbt, seed_dir)
            if not os.path.exists(os.path.join(folder, "summary.toml")):
                continue
            for m in sorted(os.listdir(os.path.join(folder, "members"))):
                x = norm(final(os.path.join(folder, "members", m, "episodes.csv")))
                members.setdefault(strategy, {}).setdefault(variant, []).append(x)
                rows.append((strategy, variant, seed, m, x))
            results.setdefault(strategy, {}).setdefault(variant, []).append(
                norm(final(os.path.join(folder, "episodes.csv"))))
            if strategy != STRATEGIES[0]:
                continue
            finals = {g: final(os.path.join(RUNS, variant, f"fixed-{g}", seed_dir, "episodes.csv"))
                      for g in GRID}
            grid7.setdefault(variant, []).append(norm(max(finals.values())))
            grid4.setdefault(variant, []).append(norm(max(finals[g] for g in GRID4)))

with open(os.path.join(RESULTS, "pbt_scores.csv"), "w") as f:
    f.write("strategy,variant,seed,member,normalised_final\n")
    for st, v, sd, m, x in rows:
        f.write(f"{st},{v},{sd},{m},{x:.6f}\n")

print("| what | runs per seed | IQM normalised score [95%] | mean | variants |")
print("|---|---|---|---|---|")
table = []
for st in STRATEGIES:
    if st in results:
        table.append((f"{st}: the population's result (best last round)", 4, results[st]))
        table.append((f"{st}: every member, as a run", 4, members[st]))
table += [("grid search, best of 7 fixed gammas per seed (after the fact)", 7, grid7),
          ("grid search, best of 0.5 / 0.85 / 0.97 / 0.995 per seed", 4, grid4)]
for name, cost, groups in table:
    g = [groups[v] for v in sorted(groups)]
    pooled = [x for v in g for x in v]
    if not pooled:
        continue
    lo, hi = bootstrap(g)
    print(f"| {name} | {cost} | {iqm(pooled):.3f} [{lo:.3f}, {hi:.3f}] | {np.mean(pooled):.3f} | {len(g)} |")
