"""Many environments stepped together in C++ threads: batched numpy arrays in and out."""

from __future__ import annotations

import numpy as np

from . import _gammarl
from .env import _option_text
from .spaces import Box, Discrete, from_description


class VectorEnv:
    """``VectorEnv("tetris", num_envs=64, threads=2, seed=0, **options)``.

    Autoreset is Gymnasium's *same-step* mode (gymnasium 0.29's vector default): when an
    environment's episode ends, ``step`` returns the first observation of its next episode in
    ``obs``, and the last observation of the one that ended in
    ``info["final_observation"][i]`` (valid where ``info["_final_observation"][i]``). Episodes
    that ended are listed in ``info["episodes"]`` (env index, return, length, metrics).

    Each call returns fresh arrays: one copy of gammarl's contiguous buffers per step (not one
    per environment), so arrays kept from earlier steps stay valid."""

    def __init__(self, name: str, num_envs: int, threads: int = 1, seed: int | None = None,
                 **options):
        if num_envs < 1:
            raise ValueError(f"num_envs = {num_envs} is invalid: expected an integer >= 1")
        if threads < 1:
            raise ValueError(f"threads = {threads} is invalid: expected an integer >= 1")
        self.name = name
        self.num_envs = int(num_envs)
        self._envs = _gammarl.VectorEnv(name, {k: _option_text(v) for k, v in options.items()},
                                        self.num_envs, int(threads))
        self.single_observation_space = from_description(self._envs.observation_space)
        self.single_action_space = from_description(self._envs.action_space)
        obs = self.single_observation_space
        self.observation_space = Box(np.broadcast_to(obs.low, (self.num_envs, *obs.shape)),
                                     np.broadcast_to(obs.high, (self.num_envs, *obs.shape)))
        self.metric_names = list(self._envs.metric_names)
        self._seed = seed

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Environment i is seeded ``seed + i`` (as gammarl's trainer seeds them)."""
        if options:
            raise ValueError("VectorEnv.reset(options=...) is not supported")
        seed = self._seed if seed is None else seed
        if seed is None:
            seed = int(np.random.default_rng().integers(2**31))
        if int(seed) < 0:
            raise ValueError(f"seed = {seed} is invalid: expected an integer >= 0")
        return self._envs.reset(int(seed)), {}

    def step(self, actions):
        # Shapes are checked by gammarl (one line naming the counts).
        dtype = np.int64 if isinstance(self.single_action_space, Discrete) else np.float32
        actions = np.ascontiguousarray(actions, dtype)
        obs, rewards, terminated, truncated, failures, finals, episodes = self._envs.step(actions)
        ended = terminated | truncated
        info = {"final_observation": finals, "_final_observation": ended, "failure": failures,
                "episodes": episodes}
        return obs, rewards, terminated, truncated, info

    def close(self):
        pass
