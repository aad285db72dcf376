"""The paper's discount schedules for any training loop: fixed, progressive and adaptive
(shared/design/discount.md, docs/discount.md), the same objects gammarl's trainer uses."""

from __future__ import annotations

import numpy as np

from . import _gammarl


class Schedule:
    """A discount schedule. Ask ``.gamma`` (the discount to learn with) before each update,
    tell ``.observe(...)`` what the update measured after it.

    ``.gammas``: the discounts your critic should value (``gammas[0] == gamma``; the
    adaptive rule with ``critic="shared"`` adds gamma_hi). ``.probe_gammas``: with
    ``critic="separate"`` (the default) the adaptive rule compares A(gamma_lo) and
    A(gamma_hi) measured by two probe critics of your own: these are their discounts (empty
    once frozen)."""

    def __init__(self, **fields):
        self._s = _gammarl.Schedule(fields)

    kind = property(lambda self: self._s.kind)
    gamma = property(lambda self: self._s.gamma)
    gammas = property(lambda self: list(self._s.gammas))
    probe_gammas = property(lambda self: list(self._s.probe_gammas))
    frozen = property(lambda self: self._s.frozen, doc="True once gamma will never change")
    learning_rate_scale = property(lambda self: self._s.learning_rate_scale)

    def observe(self, *, advantage_lo: float = 0.0, advantage_hi: float = 0.0,
                td_error_sq: float = 0.0, env_steps: int = 0, samples_lo=None, samples_hi=None):
        """One update's measurements: the batch means of the un-normalised advantages under
        gamma_lo and gamma_hi, the mean squared TD error of the gamma_lo critic, the environment
        steps so far. ``samples_lo`` / ``samples_hi``: the per-sample advantages behind the
        means, for ``min_z`` (the rule moves only when the difference exceeds min_z standard
        errors)."""
        lo = None if samples_lo is None else np.asarray(samples_lo, np.float32).ravel()
        hi = None if samples_hi is None else np.asarray(samples_hi, np.float32).ravel()
        if (lo is None) != (hi is None):
            raise ValueError("observe: give both samples_lo and samples_hi, or neither")
        self._s.observe(int(env_steps), float(advantage_lo), float(advantage_hi),
                        float(td_error_sq), lo, hi)

    def log_values(self) -> dict:
        return dict(self._s.log_values())

    def state(self) -> dict:
        return dict(self._s.state())

    def load_state(self, state: dict):
        self._s.load_state({str(k): float(v) for k, v in state.items()})

    def __repr__(self):
        return f"gammarl.discount.Schedule({self.kind}, gamma={self.gamma:.4f}, frozen={self.frozen})"


def make(kind: str = "fixed", **fields) -> Schedule:
    """``gammarl.discount.make(kind="adaptive", gamma_lo=0.5, gamma_hi=0.99, step=0.01)``.
    Fields and defaults as in the ``[discount]`` table of a run config (docs/configuration.md):
    without a kind, a fixed 0.99, the library's default. An unknown field or a bad value
    raises ValueError naming it."""
    return Schedule(kind=kind, **fields)


def gae(rewards, values, next_values, terminated, ended, gammas, lam: float = 0.95):
    """Generalised advantage estimation for one discount or several at once, time-major
    (T, N) arrays as gammarl's PPO uses (ppo/gae.hpp): ``next_values`` is V of the true next
    state (of the final observation for a truncated step), ``ended`` is terminated or
    truncated. ``values`` / ``next_values`` may carry a leading axis, one per discount.

    Returns ``(advantages, returns, td_error_sq)``: (T, N) arrays and a float for one
    discount; for a list of discounts (H, T, N) arrays and a list of H floats."""
    single = np.ndim(gammas) == 0
    gammas = [float(gammas)] if single else [float(g) for g in gammas]
    rewards = np.asarray(rewards, np.float32)
    if rewards.ndim != 2:
        raise ValueError(f"rewards must be (T, N), got shape {rewards.shape}")
    values = np.asarray(values, np.float32)
    next_values = np.asarray(next_values, np.float32)
    if values.ndim == 2:
        values = np.broadcast_to(values, (len(gammas), *values.shape))
        next_values = np.broadcast_to(next_values, (len(gammas), *next_values.shape))
    if values.shape[0] != len(gammas) or next_values.shape != values.shape:
        raise ValueError(f"values {values.shape} and next_values {next_values.shape} must be "
                         f"(T, N) or ({len(gammas)}, T, N)")
    term = np.asarray(terminated, np.uint8)
    end = np.asarray(ended, np.uint8)
    out = [_gammarl.compute_gae(rewards, values[h], next_values[h], term, end, g, float(lam))
           for h, g in enumerate(gammas)]
    if single:
        return out[0]
    return (np.stack([o[0] for o in out]), np.stack([o[1] for o in out]), [o[2] for o in out])
