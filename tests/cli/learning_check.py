#!/usr/bin/env python3
"""A learning check in CI: one short training through `gammarl train --quiet`, then its
episodes.csv must show the learning docs/ppo.md and docs/sac.md report, so that a change
that breaks the update (and keeps determinism) fails a test.

    learning_check.py GAMMARL_BINARY CONFIG WORK_DIR --steps N --seed S --threshold T
                      --measure reach|final [--window 10] [--set section.key=value ...]

--measure reach: the 10-episode mean return reaches T at some point of the run (the measure
of docs/ppo.md: "first reached 475 at ... steps"). --measure final: the mean return of the
last 10 episodes at the end of the run is at least T (docs/sac.md's measure).
"""
import argparse
import csv
import os
import shutil
import subprocess
import sys
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("config")
    ap.add_argument("work")
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--threshold", type=float, required=True)
    ap.add_argument("--measure", choices=["reach", "final"], required=True)
    ap.add_argument("--window", type=int, default=10)
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    cmd = [a.binary, "train", "--config", a.config, "--seed", str(a.seed), "--out", a.work,
           "--quiet", "--set", f"run.total_steps={a.steps}"]
    for s in a.set:
        cmd += ["--set", s]
    start = time.monotonic()
    p = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True)
    wall = time.monotonic() - start
    name = f"{os.path.basename(a.config)} seed {a.seed}, {a.steps} steps ({wall:.1f} s)"
    if p.returncode != 0:
        print(f"FAIL {name}: `{' '.join(cmd)}` exited with {p.returncode}\n{p.stderr[-2000:]}")
        return 1
    with open(os.path.join(a.work, "episodes.csv")) as f:
        episodes = list(csv.DictReader(f))
    returns = [float(e["return"]) for e in episodes]
    steps = [int(e["env_steps"]) for e in episodes]
    if len(returns) < a.window:
        print(f"FAIL {name}: {len(returns)} episodes, fewer than the window of {a.window}")
        return 1
    means = [sum(returns[i - a.window + 1:i + 1]) / a.window
             for i in range(a.window - 1, len(returns))]
    reached = next((steps[i + a.window - 1] for i, m in enumerate(means) if m >= a.threshold),
                   None)
    ok = reached is not None if a.measure == "reach" else means[-1] >= a.threshold
    verdict = "pass" if ok else "FAIL"
    print(f"{verdict} {name}: {len(returns)} episodes; {a.window}-episode mean return: "
          f"first {means[0]:.1f}, "
          f"best {max(means):.1f}, last {means[-1]:.1f}; first >= {a.threshold:g} at "
          f"{reached if reached is not None else 'never'} env steps "
          f"(required: {'reaching it' if a.measure == 'reach' else 'the last'} >= "
          f"{a.threshold:g})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
