"""gammarl's training runs from Python: train a config, load the trained policy, read the
run's CSVs."""

from __future__ import annotations

import csv
import os
import signal
import threading

import numpy as np

from . import _gammarl


def _override_text(key: str, value) -> str:
    if isinstance(value, bool):
        value = "true" if value else "false"
    elif isinstance(value, (list, tuple)):
        value = "[" + ", ".join(str(v) for v in value) + "]"
    return f"{key}={value}"


def train(config: str | None = None, overrides: dict | None = None, out: str | None = None,
          resume: str | None = None, progress: bool = False) -> dict:
    """Trains one run, as ``gammarl train --config CONFIG --set k=v ... --out OUT``, or
    continues one (``resume=DIR``). Releases the GIL while it trains. Ctrl-C checkpoints the
    run as on the command line (resume it with ``train(resume=out)``) and then raises
    KeyboardInterrupt. Returns the summary: updates, env_steps, episodes, finished, schedule,
    gamma, frozen, frozen_at_update."""
    if resume is not None:
        if config is not None or overrides:
            raise ValueError("train(resume=DIR) continues a run with its own config: "
                             "drop config and overrides")
        config, out, resuming = "", resume, True
    else:
        if config is None or out is None:
            raise ValueError("train needs config=FILE and out=DIR (or resume=DIR)")
        resuming = False
    sets = [_override_text(k, v) for k, v in (overrides or {}).items()]
    # While it trains, gammarl's own handler catches Ctrl-C and SIGTERM (it checkpoints, then
    # returns) and restores the previous one; Python's is put back as well, from the main
    # thread (the only one that may set handlers).
    main = threading.current_thread() is threading.main_thread()
    previous = signal.getsignal(signal.SIGINT) if main else None
    try:
        summary = _gammarl.train(config, sets, str(out), resuming, progress)
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
    if not summary["finished"]:  # Ctrl-C or SIGTERM while it trained
        raise KeyboardInterrupt(f"training stopped at update {summary['updates']}; checkpointed: "
                                f"gammarl.train(resume={str(out)!r}) continues it")
    return summary


class Policy:
    """A trained agent from a run folder (its latest checkpoint): ``act(obs, greedy=True)``
    gives an int (discrete actions) or a float32 array (continuous)."""

    def __init__(self, run_dir: str, seed: int = 0):
        self._p = _gammarl.TrainedPolicy(str(run_dir), int(seed))
        self.run_dir = str(run_dir)
        self.checkpoint = self._p.checkpoint

    def act(self, obs, greedy: bool = True):
        return self._p.act(np.asarray(obs, np.float32).ravel(), bool(greedy))

    def __repr__(self):
        return f"gammarl.Policy({self.checkpoint!r})"


def load_policy(run_dir: str, seed: int = 0) -> Policy:
    return Policy(run_dir, seed)


# Columns of gammarl's CSVs that hold counts (int64); every other column is float64.
_INTEGER_COLUMNS = {"episode", "env_steps", "env", "length", "terminated", "update", "episodes",
                    "epochs", "gradient_steps", "moved", "frozen", "pieces_placed"}


def _column(name: str, values: list[str]):
    if name in _INTEGER_COLUMNS:
        try:
            return np.asarray([int(float(v)) for v in values], np.int64)
        except ValueError:
            pass  # an empty cell: read as float, NaN
    return np.asarray([float(v) if v != "" else np.nan for v in values], np.float64)


def _read_csv(path: str) -> dict:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header = rows[0]
    # A run still training may have a last line half written: only whole rows count.
    body = [r for r in rows[1:] if len(r) == len(header)]
    return {name: _column(name, [r[i] for r in body]) for i, name in enumerate(header)}


def read_run(run_dir: str) -> dict:
    """The run's CSVs as dicts of numpy arrays: ``{"episodes": {...}, "updates": {...},
    "timing": {...}}`` (columns as in docs/cli.md; counts such as update, env_steps, length
    as int64, every other column float64, an
    empty cell NaN; a half-written last line of a running run is left out), plus ``config`` (config.toml's text) and ``summary`` (summary.toml's text,
    or None while the run is unfinished)."""
    if not os.path.exists(os.path.join(run_dir, "config.toml")):
        raise ValueError(f"'{run_dir}' is not a run folder (no config.toml)")
    out = {}
    for name in ("episodes", "updates", "timing"):
        path = os.path.join(run_dir, name + ".csv")
        out[name] = _read_csv(path) if os.path.exists(path) else {}
    with open(os.path.join(run_dir, "config.toml")) as f:
        out["config"] = f.read()
    summary = os.path.join(run_dir, "summary.toml")
    out["summary"] = None
    if os.path.exists(summary):
        with open(summary) as f:
            out["summary"] = f.read()
    return out
