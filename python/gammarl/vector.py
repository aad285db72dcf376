"""Many environments stepped together in C++ threads: batched numpy arrays in and out."""

from __future__ import annotations

import numpy as np

from . import _gammarl
from ._native import NativeOwner
from .env import _integer, _option_text
from .spaces import Batched, Box, Discrete, from_description


class VectorEnv(NativeOwner):
    """``VectorEnv("tetris", num_envs=64, threads=2, seed=0, **options)``.

    Autoreset is Gymnasium's *same-step* mode (gymnasium 0.29's vector default): when an
    environment's episode ends, ``step`` returns the first observation of its next episode in
    ``obs``, and the last observation of the one that ended in
    ``info["final_observation"][i]`` (valid where ``info["_final_observation"][i]``). Episodes
    that ended are listed in ``info["episodes"]`` (env index, return, length, metrics), and,
    in Gymnasium 0.29's shape (what CleanRL's and SB3's logging loops read), in
    ``info["final_info"]``: an object array with, for each environment whose episode ended,
    that environment's last info, ``{"episode": {"r": return, "l": length, ...metrics}}``,
    and None elsewhere; ``info["_final_info"]`` is the mask. Without an ended episode the
    two keys are absent, as in Gymnasium.

    Each call returns fresh arrays: one copy of gammarl's contiguous buffers per step (not one
    per environment), so arrays kept from earlier steps stay valid.

    ``reset(seed=s)`` seeds environment i with ``s + i``; ``reset()`` without a seed uses the
    constructor's seed the first time, then seeds drawn from a stream that seed starts, so
    successive resets give new episodes, reproducibly. Not thread-safe: one Python thread
    steps a VectorEnv (a second one gets an error).

    A ``num_envs`` the machine's memory cannot hold (measured on one environment, as the
    command line does), or ``threads`` above 4 x the cores, is a ValueError before anything
    is built. ``close()`` releases the environments: reset and step then raise RuntimeError;
    a second close does nothing. A VectorEnv is also a context manager that closes it."""

    _native_attr = "_envs"

    def __init__(self, name: str, num_envs: int, threads: int = 1, seed: int | None = None,
                 **options):
        num_envs = _integer(num_envs, "num_envs", 1)
        threads = _integer(threads, "threads", 1)
        for what, value in (("num_envs", num_envs), ("threads", threads)):
            if value >= 2**63:
                raise ValueError(f"{what} = {value} is invalid: expected an integer below 2**63")
        self.name = name
        self.num_envs = num_envs
        self._envs = _gammarl.VectorEnv(name, {k: _option_text(v) for k, v in options.items()},
                                        self.num_envs, threads)
        self.single_observation_space = from_description(self._envs.observation_space)
        self.single_action_space = from_description(self._envs.action_space)
        obs = self.single_observation_space
        self.observation_space = Box(np.broadcast_to(obs.low, (self.num_envs, *obs.shape)),
                                     np.broadcast_to(obs.high, (self.num_envs, *obs.shape)))
        self.action_space = Batched(self.single_action_space, self.num_envs)
        self.metric_names = list(self._envs.metric_names)
        self._seed = None if seed is None else _integer(seed, "seed", 0)
        self._seeds = None  # the stream of seeds for resets without one

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Environment i is seeded ``seed + i`` (as gammarl's trainer seeds them)."""
        if options:
            raise ValueError("VectorEnv.reset(options=...) is not supported")
        envs = self._native()
        if seed is not None:
            seed = _integer(seed, "seed", 0)
            self._seeds = np.random.default_rng(seed)
        elif self._seeds is None:
            first = self._seed if self._seed is not None else int(np.random.default_rng().integers(2**31))
            self._seeds, seed = np.random.default_rng(first), first
        else:
            seed = int(self._seeds.integers(2**31))
        self.action_space.seed(seed)
        return envs.reset(seed), {}

    def step(self, actions):
        envs = self._native()
        # Shapes are checked by gammarl (one line naming the counts).
        if isinstance(self.single_action_space, Discrete):
            actions = np.asarray(actions)
            if not np.issubdtype(actions.dtype, np.integer):
                raise ValueError(f"actions of {self.name} are integers: got {actions.dtype}")
            actions = np.ascontiguousarray(actions, np.int64)
        else:
            actions = np.ascontiguousarray(actions, np.float32)
        obs, rewards, terminated, truncated, failures, finals, episodes = envs.step(actions)
        ended = terminated | truncated
        info = {"final_observation": finals, "_final_observation": ended, "failure": failures,
                "episodes": episodes}
        if episodes:
            final_info = np.full(self.num_envs, None, dtype=object)
            for e in episodes:
                episode = {"r": np.float64(e["return"]), "l": np.int64(e["length"])}
                episode.update((k, e[k]) for k in self.metric_names)
                final_info[e["env"]] = {"episode": episode, "terminated": bool(e["terminated"])}
            info["final_info"], info["_final_info"] = final_info, ended.copy()
        return obs, rewards, terminated, truncated, info

    def _closed_name(self):
        return f"VectorEnv({self.name!r})"
