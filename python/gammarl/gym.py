"""Gymnasium interop, where ``gymnasium`` is importable (Debian does not package it; pip or
a checkout on PYTHONPATH). Then:

- ``gammarl.make(name, ...)`` returns a ``GymnasiumEnv``: a real ``gymnasium.Env`` with
  ``gymnasium.spaces`` spaces, so Gymnasium's wrappers, its env checker and the libraries
  built on it (SB3, CleanRL) take it;
- every gammarl environment is registered as ``gammarl/<name>`` when gammarl is imported:
  ``gymnasium.make("gammarl/tetris", width=12)``, or ``gymnasium.make("gammarl:gammarl/tetris")``
  without importing gammarl first.

Without gymnasium nothing here runs and ``gammarl.make`` returns a ``gammarl.Env``, which has
the same API with gammarl's own spaces.
"""

from __future__ import annotations

import importlib.util

import numpy as np

from . import spaces as _spaces

NAMESPACE = "gammarl"


def available() -> bool:
    """Whether gymnasium can be imported (looked up without importing it)."""
    return importlib.util.find_spec("gymnasium") is not None


def to_gymnasium_space(space):
    """gymnasium.spaces.Discrete / Box for a gammarl space."""
    import gymnasium
    if isinstance(space, _spaces.Discrete):
        return gymnasium.spaces.Discrete(space.n)
    return gymnasium.spaces.Box(space.low, space.high, space.shape, np.float32)


def _base():
    import gymnasium
    return gymnasium.Env


_CLASS = None


def _gymnasium_env_class():
    """GymnasiumEnv, defined on first use (its base class is gymnasium.Env)."""
    global _CLASS
    if _CLASS is not None:
        return _CLASS

    class GymnasiumEnv(_base()):
        """A gammarl environment as a ``gymnasium.Env``: reset, step, render and close call
        the gammarl.Env it holds (``.gammarl_env``); spaces are gymnasium's; every other
        attribute (``compute_reward``, ``metric_names``, ``options``) is the gammarl.Env's.
        The end-of-episode record is ``info["gammarl_episode"]`` (``info["episode"]`` is
        RecordEpisodeStatistics')."""

        def __init__(self, name: str, render_mode: str | None = None, **options):
            from .env import Env
            self.gammarl_env = Env(name, render_mode=render_mode, **options)
            self.observation_space = to_gymnasium_space(self.gammarl_env.observation_space)
            self.action_space = to_gymnasium_space(self.gammarl_env.action_space)
            self.metadata = dict(self.gammarl_env.metadata)
            self.render_mode = render_mode

        def reset(self, *, seed=None, options=None):
            # gammarl checks the seed first (its ValueError names it), then np_random and the
            # action space are seeded from it as Gymnasium's own environments do.
            result = self.gammarl_env.reset(seed=seed, options=options)
            if seed is not None:
                super().reset(seed=int(seed))
                self.action_space.seed(int(seed))
            return result

        def step(self, action):
            # info["episode"] belongs to Gymnasium's RecordEpisodeStatistics (which refuses an
            # env that sets it): gammarl's end-of-episode record (return, length and metrics
            # such as lines_cleared) is info["gammarl_episode"] here.
            obs, reward, terminated, truncated, info = self.gammarl_env.step(action)
            if "episode" in info:
                info["gammarl_episode"] = info.pop("episode")
            return obs, reward, terminated, truncated, info

        def render(self):
            return self.gammarl_env.render()

        def close(self):
            self.gammarl_env.close()

        def __getattr__(self, name):
            if name == "gammarl_env":  # not set yet: __init__ failed part way
                raise AttributeError(name)
            return getattr(self.gammarl_env, name)

        def __repr__(self):
            return f"GymnasiumEnv({self.gammarl_env!r})"

    _CLASS = GymnasiumEnv
    return _CLASS


def make_gymnasium_env(name: str, **kwargs):
    """A GymnasiumEnv (the entry point of the ``gammarl/<name>`` registrations)."""
    return _gymnasium_env_class()(name, **kwargs)


def register_envs() -> list[str]:
    """Registers every gammarl environment with Gymnasium as ``gammarl/<name>`` (once; done on
    ``import gammarl`` where gymnasium is importable) and returns the ids."""
    import gymnasium
    from . import _gammarl
    ids = []
    for name in _gammarl.env_names():
        if name.startswith("py:"):  # a Python environment given to train(env=): it is yours
            continue
        env_id = f"{NAMESPACE}/{name}"
        if env_id not in gymnasium.registry:
            # No max_episode_steps: the cap is gammarl's own (the environment truncates, and
            # an option that changes it applies); Gymnasium's TimeLimit is not added on top.
            gymnasium.register(id=env_id, entry_point=make_gymnasium_env, kwargs={"name": name})
        ids.append(env_id)
    return ids
