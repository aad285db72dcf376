"""gammarl's training runs from Python: train a config, load the trained policy, read the
run's CSVs."""

from __future__ import annotations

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


def _run_env_name(run_dir: str) -> str:
    """run.env of a run folder's config.toml."""
    import tomllib
    path = os.path.join(str(run_dir), "config.toml")
    try:
        with open(path, "rb") as f:
            return str(tomllib.load(f).get("run", {}).get("env", ""))
    except FileNotFoundError:
        raise ValueError(f"'{run_dir}' is not a run folder (no config.toml)") from None


def _register_for_run(env, run_dir: str, max_episode_steps) -> None:
    """Registers ``env`` under the name the run recorded (py:NAME)."""
    from . import custom_env
    recorded = _run_env_name(run_dir)
    if not recorded.startswith("py:"):
        raise ValueError(f"env = {env!r} is invalid for '{run_dir}': that run trained the "
                         f"built-in environment {recorded!r}; drop env=")
    custom_env.register(env, recorded[3:], max_episode_steps)


def train(config: str | None = None, overrides: dict | None = None, out: str | None = None,
          resume: str | None = None, progress: bool = False, env=None,
          max_episode_steps: int | None = None, _stop_after_updates: int = -1) -> dict:
    """Trains one run, as ``gammarl train --config CONFIG --set k=v ... --out OUT``, or
    continues one (``resume=DIR``). Releases the GIL while it trains. Ctrl-C checkpoints the
    run as on the command line (resume it with ``train(resume=out)``) and then raises
    KeyboardInterrupt. Returns the summary: updates, env_steps, episodes, finished, schedule,
    gamma, frozen, frozen_at_update.

    ``env``: your own environment (an object with Gymnasium's API, or a factory of one; see
    ``gammarl.custom_env``), trained by the C++ learner named by ``run.algo`` (ppo needs
    discrete actions, sac continuous ones). The run records it as ``run.env = "py:NAME"``;
    without ``config`` every field takes its default, so overrides alone configure the run.
    To resume such a run, pass the same ``env`` again with ``resume``.

    ``_stop_after_updates`` (tests): stop with a checkpoint after that many updates of this
    call, as ``gammarl train --stop-after-updates``; the summary then says finished = False."""
    overrides = dict(overrides or {})
    if resume is not None:
        if config is not None or overrides:
            raise ValueError("train(resume=DIR) continues a run with its own config: "
                             "drop config and overrides")
        if env is not None:
            _register_for_run(env, resume, max_episode_steps)
        config, out, resuming = "", resume, True
    else:
        if out is None or (config is None and env is None):
            raise ValueError("train needs out=DIR and config=FILE or env=ENV (or resume=DIR)")
        if env is not None:
            from . import custom_env
            if "run.env" in overrides:
                raise ValueError("give env= or overrides['run.env'], not both")
            name = custom_env.register(env, max_episode_steps=max_episode_steps)
            overrides["run.env"] = f'"{name}"'  # TOML string (a bare word may not hold ':')
        elif max_episode_steps is not None:
            raise ValueError("max_episode_steps applies to env=; a built-in environment takes "
                             "its cap from its options")
        config = "" if config is None else str(config)
        resuming = False
    sets = [_override_text(k, v) for k, v in overrides.items()]
    # While it trains, gammarl's own handler catches Ctrl-C and SIGTERM (it checkpoints, then
    # returns) and restores the previous one; Python's is put back as well, from the main
    # thread (the only one that may set handlers).
    main = threading.current_thread() is threading.main_thread()
    previous = signal.getsignal(signal.SIGINT) if main else None
    try:
        summary = _gammarl.train(config, sets, str(out), resuming, progress,
                                 int(_stop_after_updates))
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
    if not summary["finished"] and _stop_after_updates < 0:  # Ctrl-C or SIGTERM while it trained
        raise KeyboardInterrupt(f"training stopped at update {summary['updates']}; checkpointed: "
                                f"gammarl.train(resume={str(out)!r}) continues it")
    return summary


class Policy:
    """A trained agent from a run folder (its latest checkpoint): ``act(obs, greedy=True)``
    gives an int (discrete actions) or a float32 array (continuous); for a batch of
    observations (B, ...) an int64 array (B,) or a float32 array (B, D). ``greedy=True``
    (the default, as ``gammarl eval`` and SB3's evaluation) takes the most likely action
    (the Gaussian's mean), ``greedy=False`` samples.

    ``act(obs, return_info=True)`` gives ``(action, value, log_prob)`` instead (PPO; float32,
    one per observation): the agent's V(s) at the discount it learned with last (``gamma``;
    with ``ppo.normalize_rewards``, the value of the scaled rewards) and log pi(a|s) of the
    action chosen (continuous: of the Gaussian sample before it is clipped to the bounds, as
    training takes it). A SAC policy raises ValueError: its critics value state-action pairs."""

    def __init__(self, run_dir: str, seed: int = 0, env=None):
        if env is not None:  # a run of your own environment: register it again (train(env=))
            _register_for_run(env, run_dir, None)
        self._p = _gammarl.TrainedPolicy(str(run_dir), int(seed))
        self.run_dir = str(run_dir)
        self.checkpoint = self._p.checkpoint

    @property
    def observation_size(self) -> int:
        return self._p.observation_size

    @property
    def gamma(self) -> float:
        """The learning discount of the run's schedule at this checkpoint."""
        return self._p.gamma

    def act(self, obs, greedy: bool = True, return_info: bool = False):
        obs = np.asarray(obs, np.float32)
        size = self._p.observation_size
        batched = obs.ndim >= 2 and obs.shape[0] > 0 and obs.size == obs.shape[0] * size
        if obs.size != size and not batched:
            raise ValueError(f"an observation of {obs.size} values (shape {obs.shape}) for a policy "
                             f"of {size} (or a batch of them, (B, ...))")
        count = obs.shape[0] if batched else 1
        actions, values, log_probs = self._p.act_batch(obs.ravel(), count, bool(greedy),
                                                       bool(return_info))
        if not batched:
            actions = int(actions[0]) if self._p.discrete else actions[0]
            if return_info:
                values, log_probs = float(values[0]), float(log_probs[0])
        return (actions, values, log_probs) if return_info else actions

    def __repr__(self):
        return f"gammarl.Policy({self.checkpoint!r})"


def load_policy(run_dir: str, seed: int = 0, env=None) -> Policy:
    return Policy(run_dir, seed, env)


# Columns of gammarl's CSVs that hold counts (int64); every other column is float64.
_INTEGER_COLUMNS = {"episode", "env_steps", "env", "length", "terminated", "update", "episodes",
                    "epochs", "gradient_steps", "moved", "frozen", "pieces_placed"}


# The first columns of each CSV, fixed by the trainer (gammarl/train/trainer.cpp); the
# environment's metrics, the learner's and the schedule's columns follow them.
_REQUIRED_COLUMNS = {"episodes": ["episode", "env_steps", "env", "return", "length", "terminated"],
                     "updates": ["update", "env_steps", "episodes"],
                     "timing": ["update", "env_steps", "wall_s", "steps_per_s"]}


def _read_text(path: str, what: str) -> str:
    """The file's text, or ValueError naming it where it is not UTF-8 (a damaged file)."""
    with open(path, "rb") as f:
        data = f.read()
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ValueError(f"'{path}' is not {what}: it is not UTF-8 text (byte "
                         f"0x{data[e.start]:02x} at offset {e.start})") from None


def _column(path: str, name: str, values: list[str]):
    """One column (its cells from line 2 on); a cell that is not a number is a ValueError."""
    out = np.empty(len(values), np.float64)
    for k, v in enumerate(values):
        try:
            out[k] = float(v) if v != "" else np.nan  # an empty cell: NaN
        except ValueError:
            raise ValueError(f"'{path}' is not a gammarl CSV: line {k + 2}, column '{name}': "
                             f"{v!r} is not a number") from None
    if name in _INTEGER_COLUMNS and np.isfinite(out).all():
        return np.asarray([int(v) if v.lstrip("-").isdigit() else int(float(v)) for v in values],
                          np.int64)
    return out


def _read_csv(path: str, name: str) -> dict:
    text = _read_text(path, "a gammarl CSV")
    if not text:
        return {}  # a run just started: nothing written yet
    if "\0" in text:
        raise ValueError(f"'{path}' is not a gammarl CSV: it holds NUL bytes")
    # A run still training may have its last line half written (every whole line ends in a
    # newline): it is left out, whether or not all its values are there yet.
    lines = text.split("\n")[:-1]
    if not lines:
        return {}
    header = lines[0].split(",")
    required = _REQUIRED_COLUMNS[name]
    if header[:len(required)] != required:
        shown = len(required) + 3
        found = ",".join(header[:shown]) + (",..." if len(header) > shown else "")
        raise ValueError(f"'{path}' is not a gammarl CSV: its header should start with "
                         f"{','.join(required)}, found {found[:200]}")
    rows = [line.split(",") for line in lines[1:]]
    for k, row in enumerate(rows):
        if len(row) != len(header):
            raise ValueError(f"'{path}' is not a gammarl CSV: line {k + 2} has {len(row)} values, "
                             f"the header {len(header)}")
    return {column: _column(path, column, [r[i] for r in rows])
            for i, column in enumerate(header)}


def read_run(run_dir: str) -> dict:
    """The run's CSVs as dicts of numpy arrays: ``{"episodes": {...}, "updates": {...},
    "timing": {...}}`` (columns as in docs/cli.md; counts such as update, env_steps, length
    as int64, every other column float64, an empty cell NaN; a half-written last line of a
    running run is left out), plus ``config`` (config.toml's text) and ``summary``
    (summary.toml's text, or None while the run is unfinished). A damaged file (not UTF-8
    text, a header without the trainer's first columns, a row of the wrong length before the
    last line, a cell that is not a number) is a ValueError naming the file and what is
    wrong."""
    if not os.path.exists(os.path.join(run_dir, "config.toml")):
        raise ValueError(f"'{run_dir}' is not a run folder (no config.toml)")
    out = {}
    for name in ("episodes", "updates", "timing"):
        path = os.path.join(run_dir, name + ".csv")
        out[name] = _read_csv(path, name) if os.path.exists(path) else {}
    out["config"] = _read_text(os.path.join(run_dir, "config.toml"), "a gammarl config")
    summary = os.path.join(run_dir, "summary.toml")
    out["summary"] = _read_text(summary, "a gammarl summary") if os.path.exists(summary) else None
    return out
