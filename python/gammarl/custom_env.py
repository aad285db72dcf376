"""Your own environment in gammarl's trainers: ``gammarl.train(env=...)`` registers it here.

An environment is any object with Gymnasium's API (a ``gymnasium.Env`` or a plain class):
``observation_space`` (a Box), ``action_space`` (a Discrete or a Box), ``reset(seed=None)``
returning ``(obs, info)`` and ``step(action)`` returning ``(obs, reward, terminated,
truncated, info)``, numpy in and out. Discrete actions arrive as ``int``, continuous ones as
a float32 array. ``info["failure"] = True`` marks a failure (goal environments' collisions).

Give a factory (a class or a function that makes one) or an instance; an instance is copied
with ``copy.deepcopy`` for each of the run's parallel environments. The copies are stepped
by the C++ trainer, which takes the GIL for each call. Their state is saved in checkpoints
with ``pickle`` so that a run resumes exactly; an environment that cannot be pickled still
trains, and resuming it is refused.
"""

from __future__ import annotations

import copy

import numpy as np

from . import _gammarl


def _space_description(space, what: str) -> dict:
    """gammarl's description of a Gymnasium-style space (gymnasium.spaces or gammarl.spaces:
    duck-typed, so gymnasium need not be installed)."""
    if space is None:
        raise ValueError(f"the environment has no {what}")
    if hasattr(space, "n") and not hasattr(space, "low"):
        start = int(getattr(space, "start", 0))
        if start != 0:
            raise ValueError(f"{what} = {space!r} is invalid: a Discrete space must start at 0")
        n = int(space.n)
        if n < 1:
            raise ValueError(f"{what} = {space!r} is invalid: it needs at least one action")
        return {"kind": "discrete", "n": n}
    if hasattr(space, "low") and hasattr(space, "high") and hasattr(space, "shape"):
        shape = [int(d) for d in space.shape]
        low = np.broadcast_to(np.asarray(space.low, np.float32), shape).ravel()
        high = np.broadcast_to(np.asarray(space.high, np.float32), shape).ravel()
        return {"kind": "box", "shape": shape or [1], "low": low.tolist(), "high": high.tolist()}
    raise ValueError(f"{what} = {space!r} is invalid: expected a Discrete or a Box space "
                     "(gymnasium.spaces or gammarl.spaces)")


def _is_environment(obj) -> bool:
    return all(hasattr(obj, a) for a in ("reset", "step", "observation_space", "action_space"))


def _default_name(env, factory) -> str:
    """The environment's spec.id, else the factory's name (a class or a named function), else
    the instance's class name."""
    spec = getattr(env, "spec", None)
    if spec is not None and getattr(spec, "id", None):
        return str(spec.id)
    name = getattr(factory, "__name__", "")
    return name if name.isidentifier() else type(env).__name__


def register(env, name: str | None = None, max_episode_steps: int | None = None) -> str:
    """Registers ``env`` (a factory or an instance) with gammarl for this process and returns
    the name a config's ``run.env`` then uses: ``py:<name>`` (``name`` defaults to the
    environment's ``spec.id`` or its class's name). ``max_episode_steps`` caps episodes
    (truncation); by default the environment's ``spec.max_episode_steps``, else it truncates
    on its own. Registering the same name again replaces the factory."""
    if _is_environment(env):
        instance = env
        factory = lambda: copy.deepcopy(instance)  # noqa: E731: one copy per parallel env
    elif callable(env):
        factory = env
        instance = factory()
        if not _is_environment(instance):
            raise ValueError(f"env = {env!r} is invalid: calling it gave {instance!r}, which "
                             "lacks reset, step, observation_space or action_space")
    else:
        raise ValueError(f"env = {env!r} is invalid: expected an environment with Gymnasium's "
                         "API (reset, step, observation_space, action_space) or a factory of one")
    obs = _space_description(instance.observation_space, "observation_space")
    if obs["kind"] != "box":
        raise ValueError("observation_space must be a Box: gammarl's observations are float32 "
                         f"arrays (got {instance.observation_space!r})")
    act = _space_description(instance.action_space, "action_space")
    if max_episode_steps is None:
        spec = getattr(instance, "spec", None)
        max_episode_steps = getattr(spec, "max_episode_steps", None) or 0
    if int(max_episode_steps) < 0:
        raise ValueError(f"max_episode_steps = {max_episode_steps!r} is invalid: expected >= 0")
    full = "py:" + (name or _default_name(instance, factory))
    _gammarl.register_python_env(full, f"Python environment {type(instance).__name__}", factory,
                                 obs, act, int(max_episode_steps))
    return full
