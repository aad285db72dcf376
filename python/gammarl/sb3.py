"""gammarl's discount schedules in Stable-Baselines3's on-policy algorithms (PPO, A2C).

    from stable_baselines3 import PPO
    import gammarl
    from gammarl.sb3 import DiscountCallback

    model = PPO("MlpPolicy", env)
    callback = DiscountCallback(gammarl.discount.make("adaptive", gamma_lo=0.5))
    model.learn(100_000, callback=callback)   # model.gamma follows the schedule

After each rollout the callback measures what the schedule asks for, tells the schedule and
sets ``model.gamma`` and the rollout buffer's gamma to the discount of the next rollout
(SB3 computes a rollout's advantages with the gamma in force while it was collected). The
adaptive rule compares A(gamma_lo) and A(gamma_hi) measured by probe critics that share
nothing with the agent (gammarl's default, ``critic="separate"``): here ``LinearProbes``,
one ridge-regression critic on the observations per probe discount, refitted on every
rollout to its own lambda-returns. Pass ``probes=`` for critics of your own (any object
with ``measure(rollout) -> Measurement``).

Nothing here imports stable_baselines3 until DiscountCallback is built, and the logic
(``DiscountHook``) takes plain numpy arrays: tests/python/test_integrations.py checks it
against the C++ schedule's outputs without SB3 or torch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import discount as _discount


@dataclass
class Rollout:
    """One on-policy rollout, time-major: observations (T, N, ...), rewards (T, N), ended
    (T, N: the episode ended at step t), the observations after the last step (N, ...), and
    the environment steps so far."""
    observations: np.ndarray
    rewards: np.ndarray
    ended: np.ndarray
    last_observations: np.ndarray
    env_steps: int


@dataclass
class Measurement:
    advantage_lo: float
    advantage_hi: float
    td_error_sq: float
    samples_lo: np.ndarray | None = None
    samples_hi: np.ndarray | None = None


class LinearProbes:
    """Probe critics V_g(s) = w_g . [s, 1], one per discount, each refitted by ridge regression
    to its own GAE(lambda) returns after measuring. Cheap and agent-independent; as a measure
    of A(gamma) it is only as good as a linear value function on the observations."""

    def __init__(self, gammas, lam: float = 0.95, ridge: float = 1e-3):
        self.gammas = [float(g) for g in gammas]
        self.lam, self.ridge = float(lam), float(ridge)
        self.weights = None

    @staticmethod
    def features(obs, n_leading: int) -> np.ndarray:
        flat = np.asarray(obs, np.float64).reshape(*np.shape(obs)[:n_leading], -1)
        return np.concatenate([flat, np.ones((*flat.shape[:-1], 1))], axis=-1)

    def values(self, x: np.ndarray) -> np.ndarray:
        return np.stack([x @ w for w in self.weights])  # (H, ...)

    def measure(self, rollout: Rollout) -> Measurement:
        x = self.features(rollout.observations, 2)          # (T, N, F)
        x_last = self.features(rollout.last_observations, 1)  # (N, F)
        if self.weights is None:
            self.weights = [np.zeros(x.shape[-1]) for _ in self.gammas]
        values = self.values(x)
        next_values = np.concatenate([values[:, 1:], self.values(x_last)[:, None]], axis=1)
        ended = np.asarray(rollout.ended, bool)
        # After an episode's last step the next row is a new episode's state: its value is
        # not the bootstrap (GAE stops there, as terminated; SB3 has added the bootstrap of a
        # truncated step to its reward already).
        advantages, returns, td = _discount.gae(rollout.rewards, values, next_values, ended,
                                                ended, self.gammas, self.lam)
        flat = x.reshape(-1, x.shape[-1])
        gram = flat.T @ flat + self.ridge * np.eye(flat.shape[1])
        self.weights = [np.linalg.solve(gram, flat.T @ np.asarray(r, np.float64).ravel())
                        for r in returns]
        lo, hi = advantages[0], advantages[-1]
        return Measurement(float(np.mean(lo)), float(np.mean(hi)), float(td[0]), lo.ravel(), hi.ravel())


class DiscountHook:
    """The callback's logic on plain arrays: ``after_rollout(rollout)`` measures (when the
    schedule compares discounts), observes, and returns the discount of the next rollout."""

    def __init__(self, schedule, probes=None, lam: float = 0.95):
        self.schedule = schedule
        self.probes = probes
        self.lam = lam
        self.history: list[dict] = []

    def after_rollout(self, rollout: Rollout) -> float:
        # The discounts to compare: the probes' (critic="separate"), or, with critic="shared",
        # the extra heads gammarl's own critic would carry (here measured by probes too).
        gammas = self.schedule.probe_gammas
        if not gammas and len(self.schedule.gammas) > 1:
            gammas = self.schedule.gammas
        if gammas:
            if self.probes is None:
                self.probes = LinearProbes(gammas, self.lam)
            m = self.probes.measure(rollout)
            self.schedule.observe(advantage_lo=m.advantage_lo, advantage_hi=m.advantage_hi,
                                  td_error_sq=m.td_error_sq, env_steps=rollout.env_steps,
                                  samples_lo=m.samples_lo, samples_hi=m.samples_hi)
        else:  # fixed, progressive, a frozen rule: the schedule needs only the step count
            self.schedule.observe(env_steps=rollout.env_steps)
        self.history.append({"env_steps": rollout.env_steps, "gamma": self.schedule.gamma,
                             **self.schedule.log_values()})
        return self.schedule.gamma


def rollout_of(buffer, last_observations, env_steps: int) -> Rollout:
    """A Rollout from an SB3 RolloutBuffer (n_steps, n_envs, ...) after collection."""
    starts = np.asarray(buffer.episode_starts, bool)
    # SB3 marks the first step of an episode; step t ended an episode when t + 1 starts one.
    # The rollout's last step ends one when the env was reset after it (last_episode_starts).
    ended = np.zeros_like(starts)
    ended[:-1] = starts[1:]
    return Rollout(np.asarray(buffer.observations), np.asarray(buffer.rewards), ended,
                   np.asarray(last_observations), int(env_steps))


def DiscountCallback(schedule, probes=None, lam: float | None = None, verbose: int = 0):
    """An SB3 callback (stable_baselines3.common.callbacks.BaseCallback) that drives
    ``model.gamma`` by ``schedule`` (see the module's doc). Logs ``discount/gamma`` and the
    schedule's values to SB3's logger."""
    from stable_baselines3.common.callbacks import BaseCallback

    class _DiscountCallback(BaseCallback):
        def __init__(self):
            super().__init__(verbose)
            self.hook = None

        def _on_training_start(self):
            self.hook = DiscountHook(schedule, probes,
                                     lam if lam is not None else self.model.gae_lambda)
            self._set_gamma(schedule.gamma)

        def _set_gamma(self, gamma):
            self.model.gamma = gamma
            self.model.rollout_buffer.gamma = gamma

        def _on_step(self) -> bool:
            return True

        def _on_rollout_end(self):
            buffer = self.model.rollout_buffer
            rollout = rollout_of(buffer, self.locals["new_obs"], self.num_timesteps)
            rollout.ended[-1] = np.asarray(self.locals["dones"], bool)
            gamma = self.hook.after_rollout(rollout)
            self._set_gamma(gamma)
            self.logger.record("discount/gamma", gamma)
            for key, value in schedule.log_values().items():
                self.logger.record(f"discount/{key}", value)

    return _DiscountCallback()
