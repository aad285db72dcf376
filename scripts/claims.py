#!/usr/bin/env python3
"""The seed's claims, one verdict each, from a decisive sweep's run folders (issue 14).

    /usr/bin/python3 scripts/claims.py EXPERIMENT SWEEP_DIR OUT_DIR [--margin-fraction 0.1]

EXPERIMENT is tetris, reach-episodic or reach-continuing; SWEEP_DIR holds <strategy>/seed<N>/
run folders (a `gammarl sweep` output). Writes OUT_DIR/claims.md (one row per claim: the
numbers, the paired difference with its 95% interval, the p-values of the claim and of its
opposite, the verdict, and the Holm-adjusted p-values and verdict), OUT_DIR/claims.csv and
OUT_DIR/forest.png/.svg (every strategy minus the best fixed gamma, paired, 95% intervals).

The definitions below were fixed before any decisive run had finished (commit of this file),
so that the verdicts cannot be tuned to the data:

- final(run): the mean of the metric over the run's last 10% of episodes (the report's).
  (Corrected 2026-12-20, after all 240 runs had finished: the code counted ceil(10%) episodes
  where the report rounds, so the two printed slightly different finals for one run, up to
  0.03 paths in reach-continuing. Aligned with the report; no verdict changed, see
  docs/results/paper-decisive/README.md.)
- early(run): the mean of the metric over the episodes that end in the first 20% of the
  run's environment steps.
- slope(run, part): the least-squares slope of the metric against environment steps (per
  million steps) over the episodes that end in that third of the run.
- Paired difference of two strategies: over the seeds both finished (seed s gives the same
  environment seeds to every strategy), mean of the per-seed differences, 95% t-interval.
- A difference is "> 0" when its 95% interval lies above 0, "< 0" when it lies below 0.
- margin: margin_fraction x |final of the best fixed gamma| (default 10%, as `gammarl
  report`). "Equivalent": TOST at alpha 0.05, the 90% interval inside +-margin.
- Verdicts: reproduced (the claim's condition holds), not reproduced (its opposite holds
  significantly), inconclusive (neither: the interval straddles the line or the margin).
- plateau (of a strategy): the upper end of the 95% interval over seeds of slope(last third)
  lies below a quarter of the mean slope(first third), which must be positive; "still rising"
  (not reproduced) when the lower end lies at or above that quarter. (Amended 2026-12-14
  07:25 UTC, after a look at the first 2 seeds: the first rule, "the last third's interval
  contains 0 and its mean is below a quarter", called a plateau from wide intervals, so
  from few seeds; this one needs the interval itself to be narrow. The interim numbers did
  not otherwise enter it.)
- "near" for a discount: the 95% interval over seeds of the final gamma lies within 0.02
  (episodic: of 0.99) or 0.05 (continuing: of 0.75); not reproduced when it lies entirely
  outside that band.
- "stops adapting early": frozen in every seed, at a mean update below a quarter of the run.
- Tetris "adaptive starts lower" (the seed's "starts lower but ends above the 0.99 agent"):
  0.99's early minus adaptive's early > 0. (Added 2026-12-17, when the restart had finished
  only fixed-0.5 runs: the list had left out that half of the seed's sentence. The interim
  look of 2026-12-14 at the lost seeds 1-2 printed no early number of adaptive.)
- reach-continuing "not monotone in gamma": the better middle gamma (0.75 or 0.85, by mean
  final) beats both 0.5 and 0.99. (Corrected 2026-12-17, before any reach run of the study had
  run: the first version compared the best fixed gamma with the other ends, so a best 0.5
  beating 0.99, a monotone result, would have read "reproduced"; a smoke run showed it.)

Amended 2026-12-22 (issue 34, after all 240 runs had finished and a review had recomputed
every number): the claims, their wording and their margins are unchanged; how each is tested
is not. Every verdict is now a test at one alpha = 0.05, with a p-value (the paired t-test
over seeds behind the intervals above; Student's t with n - 1 degrees of freedom):
- a claim "a - b > 0" (and the plateau's "slope below a quarter") is a one-sided test at
  0.05, its 90% interval clear of the line (it was the 95% interval: 0.025 on that side); a
  claim over several pairs needs every pair (its p: the largest pair's), and its opposite is
  shown by any pair below 0 (p: the smallest pair's, times the number of pairs, Bonferroni);
- "ends at or above the best fixed" is one-sided, so it is a non-inferiority test: the
  difference > -margin, one-sided at 0.05 (the 90% interval's lower end above -margin); "not
  reproduced (worse)" when the difference < -margin is shown the same way. It was a two-sided
  TOST, so being far better counted against it (Tetris adaptive: 90% [+0.24, +2.31] against
  +-0.41 read "inconclusive");
- "equivalent" (equals, and "near" a discount) is TOST at 0.05 (p: the larger of the two
  one-sided p's; "near" took the 95% interval); "differs" is |difference| > margin shown by a
  one-sided test at the same 0.05 (p: the smaller side's), where it took the 95% interval;
- "stops adapting early" counts seeds and is no test: no p-value, the same verdict both ways;
- beside each raw verdict, the Holm-adjusted one (Holm 1979): within the experiment, every
  p-value its verdicts use (each claim's and its opposite's) adjusted together, and the same
  rule applied to the adjusted p-values. The review counted about 33 claims over the three
  experiments tested with no multiplicity control.
"""
import argparse
import csv
import math
import os
import re
import sys

import numpy as np

T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
        2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
        2.060, 2.056, 2.052, 2.048, 2.045, 2.042]
T95 = [6.314, 2.920, 2.353, 2.132, 2.015, 1.943, 1.895, 1.860, 1.833, 1.812, 1.796, 1.782,
       1.771, 1.761, 1.753, 1.746, 1.740, 1.734, 1.729, 1.725, 1.721, 1.717, 1.714, 1.711,
       1.708, 1.706, 1.703, 1.701, 1.699, 1.697]
METRIC = {"tetris": "lines_cleared", "reach-episodic": "success", "reach-continuing": "paths_created"}
FIXED = ["fixed-0.5", "fixed-0.75", "fixed-0.85", "fixed-0.99"]


def interval(values, table=T975, z=1.96):
    v = np.asarray(values, float)
    n = len(v)
    if n == 0:
        return (math.nan, math.nan, math.nan, 0)
    m = float(v.mean())
    if n == 1:
        return (m, math.nan, math.nan, 1)
    half = (table[n - 2] if n - 1 <= 30 else z) * float(v.std(ddof=1)) / math.sqrt(n)
    return (m, m - half, m + half, n)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def run_seconds(path):
    """A run's training time: timing.csv's wall_s restarts at 0 in each process (a resumed run
    appends), so the sum of every process's last wall_s."""
    if not os.path.exists(path):
        return math.nan
    total, last = 0.0, 0.0
    for r in read_csv(path):
        if not r.get("wall_s"):
            continue  # a row cut off by a stop
        wall = float(r["wall_s"])
        if wall < last:
            total += last
        last = wall
    return total + last


class Run:
    def __init__(self, folder, metric):
        self.finished = os.path.exists(os.path.join(folder, "summary.toml"))
        episodes = read_csv(os.path.join(folder, "episodes.csv"))
        self.steps = np.array([float(r["env_steps"]) for r in episodes])
        self.values = np.array([float(r[metric]) for r in episodes])
        updates = read_csv(os.path.join(folder, "updates.csv"))
        self.updates = len(updates)
        self.gamma = float(updates[-1]["gamma"]) if updates else math.nan
        frozen = [int(r["update"]) for r in updates if r.get("frozen") == "1"]
        self.frozen_at = frozen[0] if frozen else None
        total = re.search(r"^total_steps = (\d+)", open(os.path.join(folder, "config.toml")).read(), re.M)
        self.total_steps = float(total.group(1)) if total else float(self.steps[-1])
        self.total_updates = self.updates
        self.run_seconds = run_seconds(os.path.join(folder, "timing.csv"))
        summary = os.path.join(folder, "summary.toml")
        if self.finished:
            m = re.search(r"^updates = (\d+)", open(summary).read(), re.M)
            self.total_updates = int(m.group(1)) if m else self.updates

    def final(self):
        # The report's count (final_value in gammarl/experiments/aggregate.cpp): 10% of the
        # episodes rounded half away from zero, at least one.
        k = max(1, int(math.floor(0.1 * len(self.values) + 0.5)))
        return float(self.values[-k:].mean())

    def early(self):
        mask = self.steps <= 0.2 * self.total_steps
        return float(self.values[mask].mean()) if mask.any() else math.nan

    def slope(self, third):
        lo, hi = third * self.total_steps / 3, (third + 1) * self.total_steps / 3
        mask = (self.steps > lo) & (self.steps <= hi)
        if mask.sum() < 3:
            return math.nan
        x = self.steps[mask] / 1e6
        return float(np.polyfit(x, self.values[mask], 1)[0])


def load(sweep_dir, metric):
    runs = {}
    for strategy in sorted(os.listdir(sweep_dir)):
        folder = os.path.join(sweep_dir, strategy)
        if not os.path.isdir(folder):
            continue
        for seed_dir in os.listdir(folder):
            m = re.fullmatch(r"seed(\d+)", seed_dir)
            path = os.path.join(folder, seed_dir)
            if m and os.path.exists(os.path.join(path, "episodes.csv")):
                run = Run(path, metric)
                if run.finished:
                    runs.setdefault(strategy, {})[int(m.group(1))] = run
    return runs


ALPHA = 0.05  # every test's level (issue 34): one-sided tests, TOST's two, and "differs"


def t_sf(t, dof):
    """P(T > t) for Student's t with an integer dof >= 1, exact (Abramowitz & Stegun 26.7.3-4:
    with theta = atan(|t| / sqrt(dof)), P(|T| <= |t|) is a finite series in cos(theta))."""
    if math.isinf(t):
        return 0.0 if t > 0 else 1.0
    theta = math.atan(abs(t) / math.sqrt(dof))
    c2, series = math.cos(theta) ** 2, 0.0
    if dof % 2:
        term = math.cos(theta)
        for k in range(1, (dof - 1) // 2 + 1):
            series += term
            term *= c2 * (2 * k) / (2 * k + 1)
        inside = 2 / math.pi * (theta + math.sin(theta) * series)
    else:
        term = 1.0
        for k in range(1, dof // 2 + 1):
            series += term
            term *= c2 * (2 * k - 1) / (2 * k)
        inside = math.sin(theta) * series
    return (1 - inside) / 2 if t >= 0 else (1 + inside) / 2


def p_above(values, line):
    """The one-sided t-test's p-value for "mean > line" (NaN with fewer than 2 values)."""
    v = np.asarray([x for x in values if not math.isnan(x)], float)
    if len(v) < 2:
        return math.nan
    m, se = float(v.mean()), float(v.std(ddof=1)) / math.sqrt(len(v))
    if se == 0:
        return 0.0 if m > line else 1.0
    return t_sf((m - line) / se, len(v) - 1)


def p_below(values, line):
    return p_above([-x for x in values], -line)


def holm(pvalues):
    """Holm's step-down adjustment (Holm 1979) of a list of p-values; NaN (no test) stays NaN
    and does not count."""
    tested = sorted((p, i) for i, p in enumerate(pvalues) if not math.isnan(p))
    adjusted, running = list(pvalues), 0.0
    for rank, (p, i) in enumerate(tested):
        running = max(running, min(1.0, (len(tested) - rank) * p))
        adjusted[i] = running
    return adjusted


class Row:
    """One claim: its numbers, the p-value of its condition and of its opposite, the words for
    each outcome; a verdict from raw or from adjusted p-values."""

    def __init__(self, claim, numbers, p_claim=math.nan, p_opposite=math.nan, yes="reproduced",
                 no="not reproduced", fixed_verdict=None):
        self.claim, self.numbers = claim, numbers
        self.p_claim, self.p_opposite = p_claim, p_opposite
        self.yes, self.no, self.fixed_verdict = yes, no, fixed_verdict
        self.p_claim_holm, self.p_opposite_holm = p_claim, p_opposite

    @staticmethod
    def decide(p_claim, p_opposite, yes, no):
        if p_claim <= ALPHA:
            return yes
        return no if p_opposite <= ALPHA else "inconclusive"  # NaN compares False: no test

    @property
    def verdict(self):
        return self.fixed_verdict or self.decide(self.p_claim, self.p_opposite, self.yes, self.no)

    @property
    def verdict_holm(self):
        return self.fixed_verdict or self.decide(self.p_claim_holm, self.p_opposite_holm, self.yes, self.no)


def fmt_p(p):
    return "" if math.isnan(p) else (f"{p:.3f}" if p >= 0.001 else f"{p:.1e}")


class Claims:
    def __init__(self, runs, margin_fraction):
        self.runs = runs
        self.rows = []
        fixed = [s for s in FIXED if s in runs]
        self.best = max(fixed, key=lambda s: np.mean([r.final() for r in runs[s].values()])) if fixed else None
        best_final = np.mean([r.final() for r in runs[self.best].values()]) if self.best else math.nan
        self.margin = margin_fraction * abs(best_final)

    def differences(self, a, b, what="final"):
        if a not in self.runs or b not in self.runs:
            return []
        seeds = sorted(set(self.runs[a]) & set(self.runs[b]))
        d = [getattr(self.runs[a][s], what)() - getattr(self.runs[b][s], what)() for s in seeds]
        return [x for x in d if not math.isnan(x)]

    def paired(self, a, b, what="final"):
        d = self.differences(a, b, what)
        m, lo90, hi90, _ = interval(d, T95, 1.645)
        return interval(d), (lo90, hi90)

    def add(self, row):
        self.rows.append(row)

    def adjust(self):
        """Holm over every p-value of this experiment's verdicts (claims' and opposites')."""
        flat = [p for r in self.rows for p in (r.p_claim, r.p_opposite)]
        adjusted = holm(flat)
        for i, r in enumerate(self.rows):
            r.p_claim_holm, r.p_opposite_holm = adjusted[2 * i], adjusted[2 * i + 1]
        return self

    @staticmethod
    def fmt(ci):
        m, lo, hi, n = ci
        return f"{m:+.3f} [{lo:+.3f}, {hi:+.3f}] (n={n})" if n >= 2 else f"{m:+.3f} (n={n})"

    def all_positive(self, claim, pairs, what="final"):
        """Every pair (a, b): a - b > 0, one-sided at ALPHA (intersection-union: the largest p);
        the opposite, some pair < 0: the smallest p times the number of pairs (Bonferroni)."""
        diffs = [self.differences(a, b, what) for a, b in pairs]
        above = [p_above(d, 0) for d in diffs]
        below = [p for p in (p_below(d, 0) for d in diffs) if not math.isnan(p)]
        p_claim = max(above) if above and not any(math.isnan(p) for p in above) else math.nan
        p_opposite = min(1.0, len(pairs) * min(below)) if below else math.nan
        text = "; ".join(f"{a} - {b}: {self.fmt(self.paired(a, b, what)[0])}" for a, b in pairs)
        self.add(Row(claim, text, p_claim, p_opposite))

    def paired_text(self, a, b):
        ci, (lo90, hi90) = self.paired(a, b)
        return f"{a} - {b}: {self.fmt(ci)}, 90% [{lo90:+.3f}, {hi90:+.3f}], margin +-{self.margin:.3f}"

    def non_inferior(self, claim, a, b):
        """a - b > -margin, one-sided at ALPHA; worse: a - b < -margin, the same way."""
        d = self.differences(a, b)
        if len(d) < 2:
            return self.add(Row(claim, f"{a} - {b}: too few paired seeds ({len(d)})"))
        self.add(Row(claim, self.paired_text(a, b), p_above(d, -self.margin), p_below(d, -self.margin),
                     yes="reproduced (non-inferior)", no="not reproduced (worse)"))

    def equivalent(self, claim, a, b):
        """TOST at ALPHA inside +-margin; differs: |a - b| > margin, one-sided at ALPHA."""
        d = self.differences(a, b)
        if len(d) < 2:
            return self.add(Row(claim, f"{a} - {b}: too few paired seeds ({len(d)})"))
        m = self.margin
        self.add(Row(claim, self.paired_text(a, b), max(p_above(d, -m), p_below(d, m)),
                     min(p_above(d, m), p_below(d, -m)),
                     yes="reproduced (equivalent)", no="not reproduced (differs)"))

    def plateau(self, claim, s):
        if s not in self.runs:
            return self.add(Row(claim, f"no finished {s} runs"))
        firsts = [r.slope(0) for r in self.runs[s].values()]
        lasts = [r.slope(2) for r in self.runs[s].values()]
        first, last = interval(firsts), interval(lasts)
        quarter = 0.25 * first[0]
        text = (f"slope per 1M steps, first third {self.fmt(first)}, last third {self.fmt(last)}; "
                f"a plateau needs the last third below {quarter:+.3f}")
        if last[3] < 2 or math.isnan(first[0]) or first[0] <= 0:
            return self.add(Row(claim, text))
        self.add(Row(claim, text, p_below(lasts, quarter), p_above(lasts, quarter),
                     no="not reproduced (still rising)"))

    def gamma_near(self, claim, s, target, band):
        if s not in self.runs:
            return self.add(Row(claim, f"no finished {s} runs"))
        gammas = [r.gamma for r in self.runs[s].values()]
        ci = interval(gammas)
        m, lo90, hi90, _ = interval(gammas, T95, 1.645)
        self.add(Row(claim, f"final gamma {ci[0]:.3f} [{ci[1]:.3f}, {ci[2]:.3f}], 90% [{lo90:.3f}, {hi90:.3f}] "
                            f"(n={ci[3]}), band {target}+-{band}",
                     max(p_above(gammas, target - band), p_below(gammas, target + band)),
                     min(p_above(gammas, target + band), p_below(gammas, target - band))))

    def stops_early(self, claim, s):
        if s not in self.runs:
            return self.add(Row(claim, f"no finished {s} runs"))
        runs = list(self.runs[s].values())
        frozen = [r for r in runs if r.frozen_at is not None]
        fractions = [r.frozen_at / r.total_updates for r in frozen]
        mean_fraction = float(np.mean(fractions)) if fractions else math.nan
        if len(frozen) == len(runs) and mean_fraction < 0.25:
            verdict = "reproduced"
        elif len(frozen) < len(runs) or mean_fraction >= 0.25:
            verdict = "not reproduced"
        else:
            verdict = "inconclusive"
        where = (f", at {mean_fraction:.2f} of the run on average (update {np.mean([r.frozen_at for r in frozen]):.0f})"
                 if frozen else "")
        self.add(Row(claim, f"frozen in {len(frozen)} of {len(runs)} runs{where} (a count, no test)",
                     fixed_verdict=verdict))


def evaluate(experiment, runs, margin_fraction):
    c = Claims(runs, margin_fraction)
    adaptive_like = [s for s in runs if s.startswith("adaptive")]
    if experiment == "tetris":
        c.all_positive("0.99 rises fastest early (early = first 20% of steps)",
                       [("fixed-0.99", s) for s in FIXED[:3]], "early")
        c.plateau("0.99 then plateaus", "fixed-0.99")
        c.all_positive("the lowest gamma (0.5) is worst", [(s, "fixed-0.5") for s in FIXED[1:]])
        middle = max(("fixed-0.75", "fixed-0.85"), key=lambda s: np.mean([r.final() for r in runs.get(s, {}).values()] or [-1e9]))
        c.all_positive(f"a middle gamma ({middle}) ends above 0.99", [(middle, "fixed-0.99")])
        c.gamma_near("progressive ends near 0.99", "progressive", 0.99, 0.02)
        for s in adaptive_like:
            c.all_positive(f"{s} starts lower than 0.99 (early = first 20% of steps)", [("fixed-0.99", s)], "early")
            c.non_inferior(f"{s} ends at or above the best fixed ({c.best})", s, c.best)
            c.all_positive(f"{s} ends above the 0.99 agent", [(s, "fixed-0.99")])
    elif experiment == "reach-episodic":
        c.all_positive("success rises with gamma", [("fixed-0.75", "fixed-0.5"), ("fixed-0.85", "fixed-0.75"),
                                                    ("fixed-0.99", "fixed-0.85")])
        c.all_positive("0.99 is best", [("fixed-0.99", s) for s in FIXED[:3]])
        for s in adaptive_like:
            c.gamma_near(f"{s}'s gamma converges near 0.99", s, 0.99, 0.02)
            c.equivalent(f"{s}'s success equals 0.99's", s, "fixed-0.99")
    elif experiment == "reach-continuing":
        others = [s for s in FIXED if s != "fixed-0.99"]
        best_other = max(others, key=lambda s: np.mean([r.final() for r in runs.get(s, {}).values()] or [-1e9]))
        middle = max(("fixed-0.75", "fixed-0.85"), key=lambda s: np.mean([r.final() for r in runs.get(s, {}).values()] or [-1e9]))
        c.all_positive(f"not monotone: a middle gamma ({middle}) beats 0.5 and 0.99",
                       [(middle, "fixed-0.5"), (middle, "fixed-0.99")])
        c.all_positive(f"0.99 is poor (below {best_other})", [(best_other, "fixed-0.99")])
        c.all_positive("0.75 is best among fixed", [("fixed-0.75", s) for s in FIXED if s != "fixed-0.75"])
        for s in adaptive_like:
            c.gamma_near(f"{s} converges near 0.75", s, 0.75, 0.05)
            c.all_positive(f"{s} ends best (above the best fixed, {c.best})", [(s, c.best)])
    else:
        raise SystemExit(f"experiment '{experiment}' is invalid: expected tetris, reach-episodic or reach-continuing")
    for s in adaptive_like:
        c.stops_early(f"{s} stops adapting early (frozen before a quarter of the run)", s)
    if "frozen-control" in runs and "adaptive" in runs:
        c.equivalent("frozen-control equals adaptive (adapting adds nothing beyond the gamma it lands on)",
                     "frozen-control", "adaptive")
    return c.adjust()


def forest(c, experiment, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "gammarl"  # the same data, the same files (no date, fixed ids)
    import matplotlib.pyplot as plt
    names = [s for s in sorted(c.runs) if s != c.best]
    cis = [c.paired(s, c.best)[0] for s in names]
    fig, ax = plt.subplots(figsize=(6, 0.45 * len(names) + 1.2))
    for i, (m, lo, hi, n) in enumerate(cis):
        ax.errorbar([m], [i], xerr=[[m - lo], [hi - m]] if n >= 2 else None, fmt="o", color="k", capsize=3)
    ax.axvline(0, color="grey", lw=1)
    if c.margin > 0:
        ax.axvspan(-c.margin, c.margin, color="tab:green", alpha=0.15, label="equivalence margin")
        # Above the axes: inside, it hid a row's interval.
        ax.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False)
    ax.set_yticks(range(len(names)), [f"{s} (n={ci[3]})" for s, ci in zip(names, cis)])
    ax.set_xlabel(f"final {METRIC[experiment]} minus {c.best} (paired, 95% interval)")
    # Two lines, left-aligned over the axes: on one line a long name ran past the figure's edge.
    ax.set_title(f"{experiment}:\neach strategy against the best fixed gamma", loc="left", pad=18, fontsize=10)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out_dir, f"forest.{ext}"), dpi=120,
                    metadata={"Date": None} if ext == "svg" else None)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("experiment")
    p.add_argument("sweep_dir")
    p.add_argument("out_dir")
    p.add_argument("--margin-fraction", type=float, default=0.1)
    a = p.parse_args()
    if a.experiment not in METRIC:
        sys.exit(f"claims.py: experiment '{a.experiment}' is invalid: expected {', '.join(METRIC)}")
    if not os.path.isdir(a.sweep_dir):
        sys.exit(f"claims.py: '{a.sweep_dir}' is not a folder")
    runs = load(a.sweep_dir, METRIC[a.experiment])
    if not any(s in runs for s in FIXED):
        sys.exit(f"claims.py: '{a.sweep_dir}' has no finished fixed-gamma run")
    os.makedirs(a.out_dir, exist_ok=True)
    c = evaluate(a.experiment, runs, a.margin_fraction)
    seeds = {s: len(v) for s, v in runs.items()}
    with open(os.path.join(a.out_dir, "claims.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["claim", "numbers", "p_claim", "p_opposite", "verdict", "p_claim_holm",
                    "p_opposite_holm", "verdict_holm"])
        w.writerows([r.claim, r.numbers, fmt_p(r.p_claim), fmt_p(r.p_opposite), r.verdict,
                     fmt_p(r.p_claim_holm), fmt_p(r.p_opposite_holm), r.verdict_holm] for r in c.rows)
    with open(os.path.join(a.out_dir, "claims.md"), "w") as f:
        f.write(f"### {a.experiment}: the seed's claims\n\n")
        f.write(f"Finished runs per strategy: {', '.join(f'{s} {n}' for s, n in seeds.items())}. "
                f"Best fixed gamma: {c.best}. Definitions: scripts/claims.py. Every verdict is a "
                f"test at alpha = {ALPHA} (p: of the claim's condition / of its opposite); "
                f"Holm: the same rule on p-values Holm-adjusted over this experiment's "
                f"{sum(not math.isnan(p) for r in c.rows for p in (r.p_claim, r.p_opposite))} "
                f"p-values.\n\n")
        f.write("| claim | measured (paired differences: mean [95% interval]) | p (claim / opposite) "
                "| verdict | Holm-adjusted p | Holm verdict |\n|---|---|---|---|---|---|\n")
        for r in c.rows:
            f.write(f"| {r.claim} | {r.numbers} | {fmt_p(r.p_claim)} / {fmt_p(r.p_opposite)} | **{r.verdict}** "
                    f"| {fmt_p(r.p_claim_holm)} / {fmt_p(r.p_opposite_holm)} | **{r.verdict_holm}** |\n")
        f.write("\n![paired differences to the best fixed gamma](forest.png)\n")
        times = [r.run_seconds for v in runs.values() for r in v.values()]
        f.write(f"\nRun time (timing.csv): {len(times)} runs, {np.nansum(times) / 60:.1f} min in all; "
                f"per strategy, the mean minutes per run: "
                + ", ".join(f"{s} {np.nanmean([r.run_seconds for r in v.values()]) / 60:.1f}"
                            for s, v in runs.items()) + ".\n")
    forest(c, a.experiment, a.out_dir)
    for r in c.rows:
        print(f"{r.verdict:28s} {r.verdict_holm:28s} {r.claim}")


if __name__ == "__main__":
    main()
