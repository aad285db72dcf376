#!/usr/bin/python3
"""Figures of one experiment of `gammarl report`: reads curves.csv and gamma.csv in DIR
(written by the report, which does the statistics) and draws curve.png/.svg (mean over
seeds with the 95% band, one line per strategy) and gamma.png/.svg (gamma over training;
dashed: the adaptive schedule's gamma_hi). With --profile: reads the report's profile.csv in
DIR (the performance profiles across tasks) and draws profile.png/.svg. Uses Debian's
python3-matplotlib."""
import argparse
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
# The same data gives the same files (committed reports do not change when remade): no date
# in the SVG, and its element ids from a fixed salt instead of a random one.
matplotlib.rcParams["svg.hashsalt"] = "gammarl"
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    rows = defaultdict(list)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            rows[row["strategy"]].append(row)
    return rows


def number(text):
    return float(text) if text not in ("", None) else float("nan")


def save(fig, directory, stem):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(directory, f"{stem}.{ext}"), dpi=120, bbox_inches="tight",
                    metadata={"Date": None} if ext == "svg" else None)
    plt.close(fig)


def same_as(drawn, strategy, data):
    """The strategy drawn before with exactly this data (e.g. frozen-control when adaptive
    ends at a fixed gamma's value, so both train the same bytes), or None; records it."""
    key = repr(data)
    twin = drawn.get(key)
    drawn.setdefault(key, strategy)
    return twin


def profile(directory):
    """Performance profiles (Agarwal et al. 2021): the fraction of runs, over all tasks, whose
    normalised score is above tau, with the report's stratified-bootstrap 95% band."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    drawn = {}
    for strategy, rows in read(os.path.join(directory, "profile.csv")).items():
        tau = [number(r["tau"]) for r in rows]
        fraction, lo, hi = ([number(r[k]) for r in rows] for k in ("fraction", "lo", "hi"))
        twin = same_as(drawn, strategy, (tau, fraction, lo, hi))
        if twin:
            ax.plot(tau, fraction, label=f"{strategy}, the same as {twin}", linewidth=1.4, linestyle="--")
            continue
        (line,) = ax.plot(tau, fraction, label=strategy, linewidth=1.4)
        ax.fill_between(tau, lo, hi, color=line.get_color(), alpha=0.15, linewidth=0)
    ax.set_xlabel("normalised final score tau (0 = worst fixed gamma, 1 = best, per task)")
    ax.set_ylabel("fraction of runs with score > tau")
    ax.set_title("performance profiles across tasks, 95% stratified-bootstrap band")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, directory, "profile")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("dir")
    parser.add_argument("--title", default="")
    parser.add_argument("--ylabel", default="")
    parser.add_argument("--profile", action="store_true", help="draw DIR/profile.csv instead")
    args = parser.parse_args()
    if args.profile:
        return profile(args.dir)

    curves = read(os.path.join(args.dir, "curves.csv"))
    fig, ax = plt.subplots(figsize=(7, 4.2))
    drawn = {}
    for strategy, rows in curves.items():
        x = [number(r["episode"]) for r in rows]
        mean = [number(r["mean"]) for r in rows]
        lo = [number(r["lo"]) for r in rows]
        hi = [number(r["hi"]) for r in rows]
        n = rows[0]["runs"]
        twin = same_as(drawn, strategy, (x, mean, lo, hi))
        if twin:  # drawn over an identical curve, it would vanish: dash it and say so
            ax.plot(x, mean, label=f"{strategy} (n={n}), the same curve as {twin}",
                    linewidth=1.4, linestyle="--")
            continue
        (line,) = ax.plot(x, mean, label=f"{strategy} (n={n})", linewidth=1.4)
        ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.18, linewidth=0)
    ax.set_xlabel("episode")
    ax.set_ylabel(args.ylabel)
    ax.set_title(f"{args.title}: mean over seeds, 95% band")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, args.dir, "curve")

    gammas = read(os.path.join(args.dir, "gamma.csv"))
    fig, ax = plt.subplots(figsize=(7, 4.2))
    drawn = {}
    for strategy, rows in gammas.items():
        x = [number(r["env_steps"]) for r in rows]
        gamma = [number(r["gamma"]) for r in rows]
        twin = same_as(drawn, strategy, (x, gamma))
        label = f"{strategy}, the same as {twin}" if twin else strategy
        (line,) = ax.plot(x, gamma, label=label, linewidth=1.4, linestyle="--" if twin else "-")
        hi = [number(r["gamma_hi"]) for r in rows]
        if any(v == v for v in hi):
            ax.plot(x, hi, linestyle="--", color=line.get_color(), linewidth=1.0,
                    label=f"{strategy}: gamma_hi")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("gamma (mean over seeds)")
    ax.set_title(f"{args.title}: discount factor over training")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, args.dir, "gamma")
    return 0


if __name__ == "__main__":
    sys.exit(main())
