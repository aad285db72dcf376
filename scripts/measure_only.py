#!/usr/bin/env python3
"""What the adaptive rule's estimator says when nothing moves (issue 34, part 3).

Reads the measure-only sweeps (configs/paper/measure-only-*.toml: discount.step = 0, so the
probe critics measure A(gamma_lo) and A(gamma_hi) at fixed discounts and updates.csv's `moved`
column logs the rule's decision: +1 raise gamma_lo, -1 lower gamma_hi, 0 none) and writes, per
experiment and pair: the share of "raise" in each tenth of the run's decisions (after the
warm-up; mean
over seeds, with each seed's range), overall, and among decisions whose difference exceeds 2
standard errors; and a figure of the share over time.

    scripts/measure_only.py SWEEP_DIR [SWEEP_DIR ...] --out docs/results/measure-only
"""
import argparse
import csv
import os
import sys

BINS = 10


def read_updates(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def decisions(rows):
    """(place among the run's decisions in [0, 1), decision, |A_lo - A_hi| / se) of every
    comparison; the warm-up's updates (and equal advantages) decide nothing."""
    found = []
    for r in rows:
        moved = int(float(r["moved"])) if r.get("moved", "") != "" else 0
        if moved == 0:
            continue
        se = float(r["adv_se"]) if r.get("adv_se") else 0.0
        z = abs(float(r["adv_lo"]) - float(r["adv_hi"])) / se if se > 0 else float("inf")
        found.append((moved, z))
    return [((i + 0.5) / len(found), moved, z) for i, (moved, z) in enumerate(found)]


def share_raise(ds):
    return sum(1 for _, m, _ in ds if m > 0) / len(ds) if ds else float("nan")


def summarise(sweep_dir):
    experiment = os.path.basename(os.path.normpath(sweep_dir))
    result = {}
    for pair in sorted(os.listdir(sweep_dir)):
        pair_dir = os.path.join(sweep_dir, pair)
        if not pair.startswith("measure-") or not os.path.isdir(pair_dir):
            continue
        seeds = []
        for seed in sorted(os.listdir(pair_dir)):
            path = os.path.join(pair_dir, seed, "updates.csv")
            if os.path.exists(os.path.join(pair_dir, seed, "summary.toml")):
                seeds.append((seed, decisions(read_updates(path))))
        if seeds:
            result[pair] = seeds
    return experiment, result


def fmt(x):
    return "" if x != x else f"{x:.2f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweeps", nargs="+")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    lines = ["| experiment | pair (gamma_lo, gamma_hi) | seeds | decisions per run | raise, overall "
             "(per seed) | raise, first tenth of the decisions | raise, last tenth | raise where z > 2 (count) |",
             "|---|---|---|---|---|---|---|---|"]
    curves = {}
    with open(os.path.join(args.out, "share_raise.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["experiment", "pair", "seed", "tenth", "decisions", "share_raise"])
        for sweep in args.sweeps:
            experiment, pairs = summarise(sweep)
            for pair, seeds in pairs.items():
                per_bin = [[] for _ in range(BINS)]
                for seed, ds in seeds:
                    for b in range(BINS):
                        part = [d for d in ds if b / BINS <= d[0] < (b + 1) / BINS]
                        share = share_raise(part)
                        per_bin[b].append(share)
                        w.writerow([experiment, pair, seed, b + 1, len(part), f"{share:.4f}"])
                mean = [sum(v) / len(v) for v in per_bin]
                curves[(experiment, pair)] = mean
                overall = [share_raise(ds) for _, ds in seeds]
                strong = [d for _, ds in seeds for d in ds if d[2] > 2]
                count = sum(len(ds) for _, ds in seeds) / len(seeds)
                lines.append(
                    f"| {experiment} | {pair.removeprefix('measure-').replace('-', ', ', 1)} | "
                    f"{len(seeds)} | {count:.0f} | {fmt(sum(overall) / len(overall))} "
                    f"({', '.join(fmt(x) for x in overall)}) | {fmt(mean[0])} | {fmt(mean[-1])} | "
                    f"{fmt(share_raise(strong))} ({len(strong)}) |")
    table = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "table.md"), "w") as f:
        f.write(table)
    print(table)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("measure_only: no matplotlib: figure skipped", file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    x = [(b + 0.5) / BINS for b in range(BINS)]
    for (experiment, pair), mean in sorted(curves.items()):
        ax.plot(x, mean, marker="o", label=f"{experiment.removeprefix('measure-only-')}: {pair.removeprefix('measure-')}")
    ax.axhline(0.5, color="grey", lw=0.8, ls="--")
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("place among the run's decisions (after the warm-up; 100k steps in all)")
    ax.set_ylabel('share of "raise" decisions')
    ax.set_title("The rule's decisions at fixed discounts (step = 0), mean of 3 seeds", fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(args.out, f"share_raise.{ext}"), dpi=120)


if __name__ == "__main__":
    main()
