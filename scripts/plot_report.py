#!/usr/bin/python3
"""Figures of one experiment of `gammarl report`: reads curves.csv and gamma.csv in DIR
(written by the report, which does the statistics) and draws curve.png/.svg (mean over
seeds with the 95% band, one line per strategy) and gamma.png/.svg (gamma over training;
dashed: the adaptive schedule's gamma_hi). With --profile: reads the report's profile.csv in
DIR (the performance profiles across tasks) and draws profile.png/.svg. With --landscape:
reads the gamma benchmark's landscape.csv, scores.csv, aggregate.csv and rank.csv in DIR and
draws landscape.png/.svg (per variant: mean final against gamma, each strategy's ending gamma
marked) and aggregate.png/.svg (IQM of normalised scores and the rank correlation, with their
95% intervals). Uses Debian's python3-matplotlib."""
import argparse
import csv
import math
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


def horizon(gamma):
    """The x axis of the landscape: log 1/(1 - gamma), the horizon's natural scale."""
    return -math.log1p(-gamma)


def landscape(directory):
    """Per variant, the fixed gammas' mean final (95% interval) against gamma, the best
    starred, and every other strategy at (the gamma it ends at, its mean final)."""
    with open(os.path.join(directory, "landscape.csv"), newline="") as f:
        grid = list(csv.DictReader(f))
    with open(os.path.join(directory, "scores.csv"), newline="") as f:
        scores = list(csv.DictReader(f))
    variants = list(dict.fromkeys(r["variant"] for r in grid))
    methods = list(dict.fromkeys(r["strategy"] for r in scores if not r["strategy"].startswith("fixed-")))
    markers = "o^sDvP*X<>"
    columns = min(4, len(variants))
    rows = (len(variants) + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(3.6 * columns, 2.9 * rows), squeeze=False)
    for i, variant in enumerate(variants):
        ax = axes[i // columns][i % columns]
        points = [r for r in grid if r["variant"] == variant]
        x = [horizon(number(r["gamma"])) for r in points]
        mean = [number(r["mean"]) for r in points]
        err = [[m - number(r["lo"]) for m, r in zip(mean, points)],
               [number(r["hi"]) - m for m, r in zip(mean, points)]]
        ax.errorbar(x, mean, yerr=err, color="0.3", linewidth=1.2, capsize=2, label="fixed gamma (95%)")
        for r, xx, m in zip(points, x, mean):
            if r["best"] == "1":
                ax.plot([xx], [m], marker="*", markersize=12, color="gold", markeredgecolor="k",
                        linestyle="none", label="best fixed")
        for j, method in enumerate(methods):
            row = [r for r in scores if r["variant"] == variant and r["strategy"] == method]
            if not row or row[0]["gamma_end"] == "":
                continue
            ax.plot([horizon(number(row[0]["gamma_end"]))], [number(row[0]["mean_final"])],
                    marker=markers[j % len(markers)], linestyle="none", markersize=6, alpha=0.85,
                    label=method, color=f"C{j}")
        ax.set_xticks(x)
        ax.set_xticklabels([r["gamma"] for r in points], rotation=60, fontsize=7)
        ax.set_title(variant, fontsize=9)
        ax.grid(alpha=0.3)
    for k in range(len(variants), rows * columns):
        axes[k // columns][k % columns].axis("off")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(6, len(labels)), fontsize=8,
               bbox_to_anchor=(0.5, -0.02))
    fig.suptitle("gamma landscape: mean final against gamma (x: log-horizon); markers: where each "
                 "strategy ends, at its mean final", fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 0.97))
    save(fig, directory, "landscape")

    aggregate = read(os.path.join(directory, "aggregate.csv"))
    rank = read(os.path.join(directory, "rank.csv"))
    names = [n for n in aggregate if n in rank]
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 0.45 * len(names) + 1.6), sharey=True)
    for y, name in enumerate(names):
        a, r = aggregate[name][0], rank[name][0]
        left.errorbar([number(a["iqm"])], [y], xerr=[[number(a["iqm"]) - number(a["iqm_lo"])],
                      [number(a["iqm_hi"]) - number(a["iqm"])]], marker="o", capsize=3, color=f"C{y}")
        if r["spearman"] != "":
            right.errorbar([number(r["spearman"])], [y], xerr=[[number(r["spearman"]) - number(r["lo"])],
                           [number(r["hi"]) - number(r["spearman"])]], marker="o", capsize=3, color=f"C{y}")
    left.set_yticks(range(len(names)))
    left.set_yticklabels(names, fontsize=8)
    left.set_xlabel("IQM of normalised final scores [95%]")
    right.set_xlabel("rank correlation: ending gamma vs best fixed gamma [95%]")
    right.axvline(0, color="0.5", linewidth=0.8)
    right.set_xlim(-1.05, 1.05)
    for ax in (left, right):
        ax.grid(alpha=0.3)
    fig.suptitle("across the benchmark's variants (stratified bootstrap)", fontsize=10)
    fig.tight_layout()
    save(fig, directory, "aggregate")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("dir")
    parser.add_argument("--title", default="")
    parser.add_argument("--ylabel", default="")
    parser.add_argument("--profile", action="store_true", help="draw DIR/profile.csv instead")
    parser.add_argument("--landscape", action="store_true", help="draw the gamma benchmark instead")
    args = parser.parse_args()
    if args.profile:
        return profile(args.dir)
    if args.landscape:
        return landscape(args.dir)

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
