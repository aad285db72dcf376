#!/usr/bin/env python3
"""Tetris steps/s through the Python package: one env (random actions drawn up front), and the
vector env (64 envs, 1 and 2 threads); the per-step overhead against the C++ figure measured
in the same run (BM_TetrisPlacements, BM_TetrisVectorEnv of build/bench/gammarl_bench).

    PYTHONPATH=build/python /usr/bin/python3 scripts/bench_python.py [build]
"""
import json
import subprocess
import sys
import time

import numpy as np

import gammarl

build = sys.argv[1] if len(sys.argv) > 1 else "build"


def best_of(fn, repeats=3):
    return max(fn() for _ in range(repeats))


def single(steps=200_000):
    env = gammarl.make("tetris")
    actions = np.random.default_rng(0).integers(36, size=steps).tolist()
    env.reset(seed=0)
    start = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - start)


def vector(threads, n=64, steps=4000):
    vec = gammarl.VectorEnv("tetris", num_envs=n, threads=threads, seed=0)
    actions = np.random.default_rng(0).integers(36, size=(steps, n))
    vec.reset()
    start = time.perf_counter()
    for a in actions:
        vec.step(a)
    return steps * n / (time.perf_counter() - start)


out = subprocess.run([f"{build}/bench/gammarl_bench", "--benchmark_filter=BM_TetrisPlacements|BM_TetrisVectorEnv/threads:./envs:64/",
                      "--benchmark_format=json", "--benchmark_min_time=1"],
                     check=True, capture_output=True, text=True).stdout
cpp = {b["name"]: b["items_per_second"] for b in json.loads(out)["benchmarks"]}
rows = [("one env", single(), cpp.get("BM_TetrisPlacements")),
        ("vector env, 64 envs, 1 thread", vector(1), next((v for k, v in cpp.items() if "threads:1/envs:64" in k), None)),
        ("vector env, 64 envs, 2 threads", vector(2), next((v for k, v in cpp.items() if "threads:2/envs:64" in k), None))]
print(f"{'Tetris':32s} {'Python steps/s':>15s} {'C++ steps/s':>13s} {'overhead/step':>14s} {'ratio':>6s}")
for name, py, c in rows:
    if c is None:
        print(f"{name:32s} {py:15,.0f}   (no C++ figure: {sorted(cpp)})")
        continue
    print(f"{name:32s} {py:15,.0f} {c:13,.0f} {1e6 / py - 1e6 / c:11.2f} us {py / c:6.3f}")
