"""scripts/claims.py, the decisive study's verdict rules, on synthetic sweeps whose answers are
known by construction: a sweep built to satisfy every Tetris claim gets "reproduced" for each,
one built against them gets "not reproduced", and two noisy seeds get "inconclusive"."""
import importlib.util
import math
import os
import subprocess
import sys
import zlib

import numpy as np
import pytest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "claims.py")
spec = importlib.util.spec_from_file_location("claims", SCRIPT)
claims = importlib.util.module_from_spec(spec)
spec.loader.exec_module(claims)

TOTAL_STEPS = 300_000
EPISODES = 300
UPDATES = 100


def write_run(folder, curve, seed, metric="lines_cleared", noise=0.1, gamma=0.9, frozen_at=None,
              timing=((0.0, 50.0),)):
    """One finished run: EPISODES episodes evenly over TOTAL_STEPS, metric = curve(fraction of
    the run) plus Gaussian noise; updates.csv ends at gamma, frozen from frozen_at on."""
    os.makedirs(folder)
    rng = np.random.default_rng(seed)
    with open(os.path.join(folder, "episodes.csv"), "w") as f:
        f.write(f"episode,env_steps,{metric}\n")
        for i in range(EPISODES):
            steps = (i + 1) * TOTAL_STEPS // EPISODES
            f.write(f"{i},{steps},{curve(steps / TOTAL_STEPS) + noise * rng.standard_normal()}\n")
    with open(os.path.join(folder, "updates.csv"), "w") as f:
        f.write("update,env_steps,gamma,frozen\n")
        for u in range(1, UPDATES + 1):
            frozen = frozen_at is not None and u >= frozen_at
            f.write(f"{u},{u * TOTAL_STEPS // UPDATES},{gamma},{1 if frozen else ''}\n")
    with open(os.path.join(folder, "config.toml"), "w") as f:
        f.write(f"[run]\ntotal_steps = {TOTAL_STEPS}\n")
    with open(os.path.join(folder, "summary.toml"), "w") as f:
        f.write(f"updates = {UPDATES}\ngamma = {gamma}\n")
    with open(os.path.join(folder, "timing.csv"), "w") as f:  # one row per process's span
        f.write("update,env_steps,wall_s,steps_per_s\n")
        for start, end in timing:
            f.write(f"1,1,{start + 1.0},1\n2,2,{end},1\n")


def make_sweep(root, strategies, seeds):
    """strategies: name -> dict(curve=..., gamma=..., frozen_at=..., noise=...)."""
    for name, spec in strategies.items():
        for s in seeds:
            write_run(os.path.join(root, name, f"seed{s}"), seed=1000 * s + zlib.crc32(name.encode()) % 997, **spec)


def verdicts(root, experiment="tetris"):
    c = claims.evaluate(experiment, claims.load(str(root), claims.METRIC[experiment]), 0.1)
    return {r.claim: r.verdict for r in c.rows}


def ramp(top):
    return lambda f: top * f


def fast_then_flat(top, knee=0.2):
    return lambda f: top * min(1.0, f / knee)


PAPER_LIKE = {  # the seed's Tetris story, by construction
    "fixed-0.5": dict(curve=lambda f: 0.2, gamma=0.5),
    "fixed-0.75": dict(curve=ramp(1.0), gamma=0.75),
    "fixed-0.85": dict(curve=ramp(2.0), gamma=0.85),
    "fixed-0.99": dict(curve=fast_then_flat(1.5), gamma=0.99),
    "progressive": dict(curve=ramp(1.5), gamma=0.99),
    "adaptive": dict(curve=ramp(2.0), gamma=0.85, frozen_at=10),
    "frozen-control": dict(curve=ramp(2.0), gamma=0.85),
}


def test_a_sweep_built_to_satisfy_every_tetris_claim_reproduces_each(tmp_path):
    make_sweep(tmp_path, PAPER_LIKE, range(1, 11))
    v = verdicts(tmp_path)
    assert v["0.99 rises fastest early (early = first 20% of steps)"] == "reproduced"
    assert v["0.99 then plateaus"] == "reproduced"
    assert v["the lowest gamma (0.5) is worst"] == "reproduced"
    assert v["a middle gamma (fixed-0.85) ends above 0.99"] == "reproduced"
    assert v["progressive ends near 0.99"] == "reproduced"
    assert v["adaptive starts lower than 0.99 (early = first 20% of steps)"] == "reproduced"
    assert v["adaptive ends at or above the best fixed (fixed-0.85)"] == "reproduced (non-inferior)"
    assert v["adaptive ends above the 0.99 agent"] == "reproduced"
    assert v["adaptive stops adapting early (frozen before a quarter of the run)"] == "reproduced"
    assert v["frozen-control equals adaptive (adapting adds nothing beyond the gamma it lands on)"] \
        == "reproduced (equivalent)"


def test_a_sweep_built_against_the_claims_refutes_them(tmp_path):
    against = {
        "fixed-0.5": dict(curve=ramp(3.0), gamma=0.5),              # the lowest gamma is best
        "fixed-0.75": dict(curve=ramp(2.0), gamma=0.75),
        "fixed-0.85": dict(curve=ramp(1.0), gamma=0.85),
        "fixed-0.99": dict(curve=lambda f: 0.1 + 0.5 * f, gamma=0.99),  # slow, still rising
        "progressive": dict(curve=ramp(1.0), gamma=0.9),           # stops far below 0.99
        "adaptive": dict(curve=lambda f: 1.0, gamma=0.8),          # starts high, never freezes, ends worse
        "frozen-control": dict(curve=ramp(3.0), gamma=0.8),
    }
    make_sweep(tmp_path, against, range(1, 11))
    v = verdicts(tmp_path)
    assert v["0.99 rises fastest early (early = first 20% of steps)"] == "not reproduced"
    assert v["0.99 then plateaus"] == "not reproduced (still rising)"
    assert v["the lowest gamma (0.5) is worst"] == "not reproduced"
    assert v["progressive ends near 0.99"] == "not reproduced"
    assert v["adaptive ends at or above the best fixed (fixed-0.5)"] == "not reproduced (worse)"
    assert v["adaptive starts lower than 0.99 (early = first 20% of steps)"] == "not reproduced"
    assert v["adaptive stops adapting early (frozen before a quarter of the run)"] == "not reproduced"
    assert v["frozen-control equals adaptive (adapting adds nothing beyond the gamma it lands on)"] \
        == "not reproduced (differs)"


def test_two_noisy_seeds_decide_nothing(tmp_path):
    noisy = {k: dict(v, noise=3.0) for k, v in PAPER_LIKE.items() if k != "progressive"}
    # Seed offsets +3i in seed 1 and -3i in seed 2 for the i-th strategy: every paired
    # difference (effects here are below 2) changes sign between the two seeds.
    for i, (name, spec) in enumerate(noisy.items()):
        for s, sign in ((1, 1), (2, -1)):
            shifted = lambda f, c=spec["curve"], o=3.0 * i * sign: c(f) + o
            write_run(os.path.join(tmp_path, name, f"seed{s}"), seed=10 * i + s, **dict(spec, curve=shifted))
    v = verdicts(tmp_path)
    decided = {k: x for k, x in v.items() if x != "inconclusive" and "stops adapting" not in k}
    assert decided == {}


def test_a_strategy_missing_from_the_sweep_is_inconclusive_not_an_error(tmp_path):
    make_sweep(tmp_path, {k: PAPER_LIKE[k] for k in ("fixed-0.5", "fixed-0.99")}, range(1, 4))
    v = verdicts(tmp_path)
    assert v["progressive ends near 0.99"] == "inconclusive"
    assert not any(k.startswith("adaptive") for k in v)


def test_unfinished_runs_are_left_out(tmp_path):
    make_sweep(tmp_path, {"fixed-0.5": PAPER_LIKE["fixed-0.5"]}, range(1, 4))
    os.remove(tmp_path / "fixed-0.5" / "seed3" / "summary.toml")
    assert sorted(claims.load(str(tmp_path), "lines_cleared")["fixed-0.5"]) == [1, 2]


def test_run_time_adds_every_process_of_a_resumed_run(tmp_path):
    write_run(tmp_path / "run", ramp(1.0), 1, timing=((0.0, 100.0), (0.0, 40.0), (0.0, 7.5)))
    assert claims.run_seconds(str(tmp_path / "run" / "timing.csv")) == pytest.approx(147.5)
    assert math.isnan(claims.run_seconds(str(tmp_path / "missing.csv")))
    with open(tmp_path / "run" / "timing.csv", "a") as f:  # a row cut off by a stop
        f.write("3,3,,\n")
    assert claims.run_seconds(str(tmp_path / "run" / "timing.csv")) == pytest.approx(147.5)


def test_the_command_writes_the_table_the_csv_and_the_forest_plot(tmp_path):
    sweep, out = tmp_path / "sweep", tmp_path / "out"
    make_sweep(sweep, PAPER_LIKE, range(1, 4))
    done = subprocess.run([sys.executable, SCRIPT, "tetris", str(sweep), str(out)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    table = (out / "claims.md").read_text()
    assert "| 0.99 then plateaus |" in table and "Run time (timing.csv): 21 runs, " in table
    for name in ("claims.csv", "forest.png", "forest.svg"):
        assert (out / name).stat().st_size > 0
    bad = subprocess.run([sys.executable, SCRIPT, "go", str(sweep), str(out)], capture_output=True, text=True)
    assert bad.returncode != 0 and "'go' is invalid" in bad.stderr


def test_stopping_early_needs_every_seed_to_freeze(tmp_path):
    make_sweep(tmp_path, {"fixed-0.99": PAPER_LIKE["fixed-0.99"]}, range(1, 11))
    for s in range(1, 11):  # frozen at update 10 of 100 in 9 seeds, never in seed 10
        write_run(tmp_path / "adaptive" / f"seed{s}", ramp(2.0), s, gamma=0.85,
                  frozen_at=None if s == 10 else 10)
    claim = "adaptive stops adapting early (frozen before a quarter of the run)"
    assert verdicts(tmp_path)[claim] == "not reproduced"
    os.remove(tmp_path / "adaptive" / "seed10" / "summary.toml")  # the 9 that froze
    assert verdicts(tmp_path)[claim] == "reproduced"


def reach_continuing_sweep(root, finals):
    make_sweep(root, {name: dict(curve=lambda f, v=v: v * f, metric="paths_created", gamma=0.9)
                      for name, v in finals.items()}, range(1, 11))
    return verdicts(root, "reach-continuing")


def test_reach_continuing_not_monotone_needs_a_middle_gamma_above_both_ends(tmp_path):
    v = reach_continuing_sweep(tmp_path / "peaked", {"fixed-0.5": 1.0, "fixed-0.75": 3.0,
                                                     "fixed-0.85": 2.0, "fixed-0.99": 0.5})
    assert v["not monotone: a middle gamma (fixed-0.75) beats 0.5 and 0.99"] == "reproduced"
    assert v["0.75 is best among fixed"] == "reproduced"
    # Falling with gamma: 0.5 best, 0.99 worst. Monotone, so not reproduced (a rule comparing
    # the best fixed gamma, 0.5, with 0.99 would have called it reproduced).
    v = reach_continuing_sweep(tmp_path / "falling", {"fixed-0.5": 3.0, "fixed-0.75": 2.0,
                                                      "fixed-0.85": 1.5, "fixed-0.99": 0.5})
    assert v["not monotone: a middle gamma (fixed-0.75) beats 0.5 and 0.99"] == "not reproduced"
    assert v["0.75 is best among fixed"] == "not reproduced"


@pytest.mark.parametrize("episodes, expected", [
    (304, 288.5),  # 30.4 -> the last 30 episodes (ceil would take 31 and give 288.0)
    (305, 289.0),  # 30.5 -> 31, rounded half away from zero as the report's std::round
    (3, 2.0),      # 0.3 -> at least one episode
])
def test_final_takes_the_reports_share_of_episodes(tmp_path, episodes, expected):
    """final(run) must be the report's number (final_value in aggregate.cpp), so that the claims
    and `gammarl report`'s table print the same paired intervals for the same runs."""
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "episodes.csv").write_text(
        "episode,env_steps,paths_created\n" + "".join(f"{i},{i + 1},{i}\n" for i in range(episodes)))
    (folder / "updates.csv").write_text("update,env_steps,gamma,frozen\n1,1,0.9,\n")
    (folder / "config.toml").write_text(f"[run]\ntotal_steps = {episodes}\n")
    assert claims.Run(str(folder), "paths_created").final() == pytest.approx(expected)
