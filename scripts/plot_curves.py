#!/usr/bin/python3
"""Learning curves from gammarl run directories, drawn with matplotlib (Debian's
python3-matplotlib). One line per group of runs: the mean over its runs, with a band
of +-1 standard deviation across runs, after a moving average over episodes.

  scripts/plot_curves.py --metric lines_cleared --out docs/results/tetris_lines \
      adaptive=runs/a1,runs/a2 fixed0.99=runs/f1,runs/f2

Writes OUT.png and OUT.svg. --gamma also draws gamma (and gamma_hi) over updates. --x both
draws the curves twice, against episodes and against environment steps (`gammarl report
RUN RUN ...` does, with each run its own group).
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def curve(run, metric, x_key, window, bins):
    rows = read_csv(f"{run}/episodes.csv")
    xs = [float(r[x_key]) for r in rows]
    ys = [float(r[metric]) for r in rows]
    smooth = []
    total = 0.0
    for i, y in enumerate(ys):
        total += y
        if i >= window:
            total -= ys[i - window]
        smooth.append(total / min(i + 1, window))
    # Resample on a common x grid so runs can be averaged.
    top = max(xs) if xs else 1.0
    grid = [top * (k + 1) / bins for k in range(bins)]
    out, j = [], 0
    for g in grid:
        while j + 1 < len(xs) and xs[j + 1] <= g:
            j += 1
        out.append(smooth[j] if xs and xs[j] <= g else float("nan"))
    return grid, out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--metric", default="return", help="episodes.csv column (return, lines_cleared, ...)")
    p.add_argument("--x", default="env_steps",
                   help="episodes.csv column for the x axis, or 'both' (episode and env_steps)")
    p.add_argument("--window", type=int, default=100, help="moving average over this many episodes")
    p.add_argument("--bins", type=int, default=200)
    p.add_argument("--gamma", action="store_true", help="add a panel with gamma over updates")
    p.add_argument("--title", default="")
    p.add_argument("--out", required=True, help="output path without extension")
    p.add_argument("groups", nargs="+", help="LABEL=RUN[,RUN...]")
    args = p.parse_args()

    xs = ["episode", "env_steps"] if args.x == "both" else [args.x]
    panels = len(xs) + (1 if args.gamma else 0)
    fig, axes = plt.subplots(1, panels, figsize=(6.5 * panels, 4.2), squeeze=False)
    g_ax = axes[0][len(xs)] if args.gamma else None
    for group in args.groups:
        label, _, runs = group.partition("=")
        color = None
        for panel, x in enumerate(xs):
            ax = axes[0][panel]
            curves = [curve(r, args.metric, x, args.window, args.bins) for r in runs.split(",")]
            grid = curves[0][0]
            n = len(curves)
            mean = [sum(c[1][k] for c in curves) / n for k in range(len(grid))]
            std = [(sum((c[1][k] - mean[k]) ** 2 for c in curves) / n) ** 0.5 for k in range(len(grid))]
            line, = ax.plot(grid, mean, label=f"{label} ({n} seed{'s' if n > 1 else ''})", color=color)
            color = line.get_color()
            if n > 1:
                ax.fill_between(grid, [m - s for m, s in zip(mean, std)], [m + s for m, s in zip(mean, std)],
                                color=color, alpha=0.2)
        if g_ax is not None:
            for i, run in enumerate(runs.split(",")):
                rows = read_csv(f"{run}/updates.csv")
                steps = [float(r["env_steps"]) for r in rows]
                g_ax.plot(steps, [float(r["gamma"]) for r in rows], color=color, alpha=0.8,
                          label=label if i == 0 else None)
                if rows and rows[0].get("gamma_hi"):
                    g_ax.plot(steps, [float(r["gamma_hi"]) for r in rows], color=color, alpha=0.5,
                              linestyle="--", label=f"{label} gamma_hi" if i == 0 else None)
    for panel, x in enumerate(xs):
        ax = axes[0][panel]
        ax.set_xlabel(x.replace("_", " "))
        ax.set_ylabel(f"{args.metric.replace('_', ' ')} per episode ({args.window}-episode moving average)")
        ax.set_title(args.title)
        ax.grid(alpha=0.3)
        ax.legend()
    if g_ax is not None:
        g_ax.set_xlabel("env steps")
        g_ax.set_ylabel("gamma")
        g_ax.set_title("discount over training")
        g_ax.grid(alpha=0.3)
        g_ax.legend()
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(f"{args.out}.{ext}", dpi=110)
    print(f"wrote {args.out}.png and {args.out}.svg")


if __name__ == "__main__":
    sys.exit(main())
