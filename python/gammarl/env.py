"""gammarl's environments with Gymnasium's API: ``make(name, **options)``, ``Env.reset`` /
``Env.step`` / ``render``, and goal-conditioned reach tasks with ``compute_reward``."""

from __future__ import annotations

import operator

import numpy as np

from . import _gammarl
from ._native import NativeOwner
from .spaces import Discrete, from_description


def _option_text(value) -> str:
    """An option as gammarl's text form: true/false, numbers, comma-separated lists."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (list, tuple, np.ndarray)):
        return ",".join(_option_text(v) for v in value)
    return str(value)


def _integer(value, what: str, minimum: int | None = None) -> int:
    """An integer argument (a Python or numpy integer, not a bool or a float), else ValueError."""
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{what} = {value!r} is invalid: expected an integer")
    try:
        number = operator.index(value)
    except TypeError:
        raise ValueError(f"{what} = {value!r} is invalid: expected an integer") from None
    if minimum is not None and number < minimum:
        raise ValueError(f"{what} = {value!r} is invalid: expected an integer >= {minimum}")
    if number >= 2**64:
        raise ValueError(f"{what} = {value!r} is invalid: expected an integer below 2**64")
    return number


def env_names() -> list[str]:
    """Every registered environment (``gammarl envs`` on the command line)."""
    return list(_gammarl.env_names())


class Env(NativeOwner):
    """One gammarl environment. Observations are float32 numpy arrays (copies: keep them);
    ``step`` returns ``(obs, reward, terminated, truncated, info)``, Gymnasium's five-tuple.

    ``info`` holds ``episode`` (return, length and the environment's metrics such as
    ``lines_cleared``) on the step that ends an episode; for goal-conditioned environments
    ``achieved_goal``, ``desired_goal``, ``is_success``, ``failure`` and ``achieved_before`` on
    every step. The goal-conditioned observation stays one flat array (the goals sit at fixed
    offsets, as gammarl's HER uses them), not Gymnasium's Dict observation.

    ``close()`` releases the C++ environment: reset, step, render and compute_reward then
    raise RuntimeError; a second close does nothing (Gymnasium's semantics). An Env is also
    a context manager that closes it.

    Not thread-safe: one Python thread per Env."""

    _native_attr = "_env"

    metadata = {"render_modes": ["ansi", "rgb_array"], "render_fps": 4}

    def __init__(self, name: str, render_mode: str | None = None, **options):
        if render_mode not in (None, "ansi", "rgb_array"):
            raise ValueError(f"render_mode = {render_mode!r} is invalid: expected None, 'ansi' "
                             "or 'rgb_array'")
        if render_mode == "ansi" and name != "tetris":
            raise ValueError(f"render_mode = 'ansi' is invalid for {name}: only tetris renders as text")
        self.name = name
        self.render_mode = render_mode
        self.options = {k: _option_text(v) for k, v in options.items()}
        self._env = _gammarl.Env(name, self.options)
        if render_mode == "rgb_array" and self._env.render_rgb() is None:
            raise ValueError(f"render_mode = 'rgb_array' is invalid for {name}: tetris, "
                             "reach-episodic and reach-continuing draw images")
        self.observation_space = from_description(self._env.observation_space)
        self.action_space = from_description(self._env.action_space)
        self.metric_names = list(self._env.metric_names)
        self.spec_max_episode_steps = self._env.max_episode_steps
        self._goal = self._env.goal
        self._achieved = None
        self._needs_reset = True

    # --- Gymnasium API ---
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if options:
            raise ValueError(f"reset(options=...) is not supported by {self.name}: "
                             "give environment options to make()")
        env = self._native()
        if seed is not None:
            seed = _integer(seed, "seed", 0)
            self.action_space.seed(seed)
        obs = env.reset(seed)
        self._needs_reset = False
        info = {}
        if self._goal is not None:
            self._achieved = self._goal_part(obs, "achieved")
            info.update(achieved_goal=self._achieved, desired_goal=self._goal_part(obs, "desired"))
        return obs, info

    def step(self, action):
        env = self._native()
        if self._needs_reset:
            raise RuntimeError(f"{self.name}: step() before reset() or after the episode ended; "
                               "call reset()")
        if isinstance(self.action_space, Discrete):
            if isinstance(action, np.ndarray) and action.shape in ((), (1,)):
                action = action.reshape(()).item() if np.issubdtype(action.dtype, np.integer) else action
            obs, reward, terminated, truncated, failure = env.step_discrete(
                _integer(action, "action"))
        else:
            obs, reward, terminated, truncated, failure = env.step_continuous(
                np.asarray(action, np.float32))
        info = {}
        if self._goal is not None:
            achieved, desired = self._goal_part(obs, "achieved"), self._goal_part(obs, "desired")
            info.update(achieved_goal=achieved, desired_goal=desired, failure=bool(failure),
                        achieved_before=self._achieved)
            dist = float(np.linalg.norm(achieved.astype(np.float64) - desired.astype(np.float64)))
            info["is_success"] = dist < self._goal["tolerance"]
            self._achieved = achieved
        if terminated or truncated:
            self._needs_reset = True
            episode = {"r": env.episode_return, "l": env.episode_steps}
            episode.update(zip(self.metric_names, env.metrics()))
            info["episode"] = episode
        return obs, float(reward), bool(terminated), bool(truncated), info

    def render(self):
        """With render_mode "rgb_array": the state as a (height, width, 3) uint8 image (Tetris:
        the board; the reach tasks: side and top views of the arm, obstacles and goal).
        Otherwise the board as text (Tetris), as Gymnasium's "ansi" render mode."""
        if self.render_mode == "rgb_array":
            return self._native().render_rgb()
        return self._native().render()

    def _closed_name(self):
        return f"{self.name}: the environment"

    # --- GoalEnv convention (reach-episodic, reach-continuing) ---
    def compute_reward(self, achieved_goal, desired_goal, info):
        """The reward of reaching ``achieved_goal`` while ``desired_goal`` was asked, as the
        environment computes it (for Hindsight Experience Replay). Batched: goals of shape
        (B, dim) (one side may be a single goal) with ``info`` one dict for all rows or a
        sequence of B dicts. ``info`` may carry ``achieved_before`` (for the shaping term) and
        ``failure`` (a collision). Where the task draws its success reward from several
        (``goal_rewards``), it is drawn from this Env's own stream, reseeded by reset(seed)."""
        return self._goal_results(achieved_goal, desired_goal, info, 0)

    def compute_terminated(self, achieved_goal, desired_goal, info):
        """Whether the transition ends the episode for that goal (a failure, or success in
        the episodic task); batched like compute_reward."""
        return self._goal_results(achieved_goal, desired_goal, info, 2)

    def _goal_results(self, achieved_goal, desired_goal, info, which):
        env = self._native()
        if self._goal is None:
            raise ValueError(f"{self.name} is not goal-conditioned")
        dim = self._goal["dim"]
        batched = np.ndim(achieved_goal) > 1 or np.ndim(desired_goal) > 1
        achieved = np.atleast_2d(np.asarray(achieved_goal, np.float32))
        desired = np.atleast_2d(np.asarray(desired_goal, np.float32))
        if achieved.shape[-1] != dim or desired.shape[-1] != dim:
            raise ValueError(f"goals of {self.name} have {dim} values: got {achieved.shape} and "
                             f"{desired.shape}")
        try:
            achieved, desired = np.broadcast_arrays(achieved, desired)
        except ValueError:
            raise ValueError(f"compute_reward: {achieved.shape[0]} achieved and {desired.shape[0]} "
                             "desired goals") from None
        rows = achieved.shape[0]
        if isinstance(info, dict) or info is None:
            infos = [info or {}] * rows
            if rows > 1 and "achieved_before" in (info or {}):
                raise ValueError("compute_reward: one info with achieved_before for several goals; "
                                 "give one info per row")
        else:
            infos = list(info)
            if len(infos) != rows:
                raise ValueError(f"compute_reward: {len(infos)} infos for {rows} goals")
        out = []
        for a, d, i in zip(achieved, desired, infos):
            before = np.asarray(i.get("achieved_before", a), np.float32)
            out.append(env.compute_reward(before, a, d, bool(i.get("failure", False)))[which])
        out = np.asarray(out, np.float64 if which == 0 else bool)
        return out if batched else out[0].item()

    def _goal_part(self, obs, which):
        start = self._goal[which]
        return obs.reshape(-1)[start:start + self._goal["dim"]].copy()

    @property
    def unwrapped(self):
        return self

    def __repr__(self):
        return f"gammarl.Env({self.name!r}, {self.options})"


def make(name: str, **options):
    """``gammarl.make("tetris", width=12, generator="bag7")``: a registered environment with its
    options as keyword arguments (``gammarl envs NAME`` lists them). A bad name, option or
    value raises ValueError with gammarl's message. Where gymnasium is importable the result
    is a ``gymnasium.Env`` (gammarl.gym.GymnasiumEnv) wrapping the gammarl.Env; otherwise the
    gammarl.Env itself (the same API, gammarl's spaces)."""
    from . import gym
    if gym.available():
        return gym.make_gymnasium_env(name, **options)
    return Env(name, **options)
