#!/usr/bin/python3
"""The c-sensitivity study of the adaptive discount (scripts/adaptive_sensitivity.sh):
reads every run's summary.toml and updates.csv under RUNS/<task>/<arm>-c<c>/seed<N>/ and
writes, in OUT: table.csv and table.md (per task, arm and c: runs, how many froze, the
frozen gamma's mean and range, the freeze update's mean and range, the share of compared
updates that raised gamma_lo), freeze.png/.svg (frozen or final gamma against c, one
point per seed) and gamma.png/.svg (gamma_lo and gamma_hi over updates, per c, seed 1).
A run that did not freeze counts with its final gamma, marked as not frozen."""
import csv
import glob
import os
import re
import statistics
import sys
import tomllib
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(runs):
    rows = []
    for summary in sorted(glob.glob(os.path.join(runs, "*", "*-c*", "seed*", "summary.toml"))):
        run = os.path.dirname(summary)
        task = os.path.basename(os.path.dirname(os.path.dirname(run)))
        arm, c = re.fullmatch(r"(.*)-c([0-9.]+)", os.path.basename(os.path.dirname(run))).groups()
        with open(summary, "rb") as f:
            s = tomllib.load(f)
        with open(os.path.join(run, "updates.csv"), newline="") as f:
            updates = list(csv.DictReader(f))
        moved = [int(float(u["moved"])) for u in updates if u.get("moved") not in ("", None)]
        rows.append({
            "task": task, "arm": arm, "c": float(c), "seed": os.path.basename(run)[4:],
            "frozen": s["frozen"], "gamma": s["gamma"], "gamma_hi": s.get("gamma_hi", s["gamma"]),
            "frozen_at": s["frozen_at_update"], "updates": s["updates"],
            "raised": sum(1 for m in moved if m == 1), "lowered": sum(1 for m in moved if m == -1),
            "trace": [(int(u["update"]), float(u["gamma"]), float(u["gamma_hi"] or "nan"))
                      for u in updates],
        })
    return rows


def describe(values, digits):
    if not values:
        return "-"
    return (f"{statistics.mean(values):.{digits}f} "
            f"[{min(values):.{digits}f}, {max(values):.{digits}f}]")


def table(rows, out):
    groups = defaultdict(list)
    for r in rows:
        groups[(r["task"], r["arm"], r["c"])].append(r)
    lines = ["| task | arm | c | runs | froze | frozen gamma, mean [min, max] | freeze update, "
             "mean [min, max] | gamma at the end, not frozen | raised / compared |",
             "|---|---|---|---|---|---|---|---|---|"]
    with open(os.path.join(out, "table.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["task", "arm", "c", "runs", "froze", "gamma_mean", "gamma_min", "gamma_max",
                    "freeze_update_mean", "freeze_update_min", "freeze_update_max",
                    "unfrozen_gamma_mean", "raised_share"])
        for (task, arm, c), g in sorted(groups.items()):
            frozen = [r for r in g if r["frozen"]]
            gammas = [r["gamma"] for r in frozen]
            at = [r["frozen_at"] for r in frozen]
            open_ = [r["gamma"] for r in g if not r["frozen"]]
            raised = sum(r["raised"] for r in g)
            compared = raised + sum(r["lowered"] for r in g)
            share = raised / compared if compared else float("nan")
            w.writerow([task, arm, c, len(g), len(frozen),
                        statistics.mean(gammas) if gammas else "", min(gammas, default=""),
                        max(gammas, default=""), statistics.mean(at) if at else "",
                        min(at, default=""), max(at, default=""),
                        statistics.mean(open_) if open_ else "", f"{share:.3f}"])
            lines.append(f"| {task} | {arm} | {c:g} | {len(g)} | {len(frozen)} | "
                         f"{describe(gammas, 3)} | {describe(at, 0)} | {describe(open_, 3)} | "
                         f"{share:.2f} |")
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    return lines


def figures(rows, out):
    tasks = sorted({r["task"] for r in rows})
    arms = sorted({r["arm"] for r in rows})
    fig, axes = plt.subplots(1, len(tasks), figsize=(5.5 * len(tasks), 4), squeeze=False)
    for ax, task in zip(axes[0], tasks):
        for k, arm in enumerate(arms):
            sel = [r for r in rows if r["task"] == task and r["arm"] == arm]
            offset = (k - (len(arms) - 1) / 2) * 0.06
            for frozen, marker in ((True, "o"), (False, "x")):
                pts = [r for r in sel if r["frozen"] == frozen]
                ax.scatter([r["c"] * (1 + offset) for r in pts], [r["gamma"] for r in pts],
                           marker=marker, color=f"C{k}", alpha=0.7,
                           label=f"{arm}, {'frozen' if frozen else 'not frozen (final)'}")
        ax.set_xscale("log")
        ax.set_xlabel("step size c")
        ax.set_ylabel("gamma where adaptation stopped")
        ax.set_title(task)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"freeze.{ext}"), dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(len(arms), len(tasks), figsize=(5.5 * len(tasks), 3.5 * len(arms)),
                             squeeze=False)
    for i, arm in enumerate(arms):
        for j, task in enumerate(tasks):
            ax = axes[i][j]
            sel = sorted((r for r in rows if r["task"] == task and r["arm"] == arm
                          and r["seed"] == "1"), key=lambda r: r["c"])
            for k, r in enumerate(sel):
                u = [t[0] for t in r["trace"]]
                ax.plot(u, [t[1] for t in r["trace"]], color=f"C{k}", label=f"c={r['c']:g}")
                ax.plot(u, [t[2] for t in r["trace"]], color=f"C{k}", linestyle="--")
            ax.set_title(f"{task}, {arm}, seed 1 (dashed: gamma_hi)")
            ax.set_xlabel("update")
            ax.set_ylabel("gamma")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"gamma.{ext}"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_sensitivity.py RUNS OUT")
    runs, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    rows = load(runs)
    if not rows:
        sys.exit(f"plot_sensitivity.py: no finished runs under {runs}")
    for line in table(rows, out):
        print(line)
    figures(rows, out)


if __name__ == "__main__":
    main()
