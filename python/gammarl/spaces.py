"""Observation and action spaces with Gymnasium's interface (without depending on gymnasium,
which Debian does not package): ``shape``, ``dtype``, ``n`` or ``low``/``high``, ``sample()``,
``contains()``, ``seed()``."""

from __future__ import annotations

import numpy as np


class Space:
    shape: tuple
    dtype: np.dtype

    def __init__(self, shape, dtype, seed=None):
        self.shape = tuple(int(d) for d in shape)
        self.dtype = np.dtype(dtype)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def __contains__(self, x):
        return self.contains(x)


class Discrete(Space):
    """{0, ..., n - 1}, as gymnasium.spaces.Discrete(n)."""

    def __init__(self, n: int, seed=None):
        super().__init__((), np.int64, seed)
        self.n = int(n)

    def sample(self) -> np.int64:
        return np.int64(self._rng.integers(self.n))

    def contains(self, x) -> bool:
        if isinstance(x, (bool, np.bool_)):
            return False
        if isinstance(x, (int, np.integer)):
            return 0 <= int(x) < self.n
        if isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
            return 0 <= int(x) < self.n
        return False

    def __repr__(self):
        return f"Discrete({self.n})"

    def __eq__(self, other):
        return isinstance(other, Discrete) and other.n == self.n


class Box(Space):
    """A float32 box with per-element bounds, as gymnasium.spaces.Box(low, high, shape)."""

    def __init__(self, low, high, shape=None, seed=None):
        shape = tuple(shape) if shape is not None else np.shape(low)
        super().__init__(shape, np.float32, seed)
        self.low = np.broadcast_to(np.asarray(low, np.float32), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, np.float32), self.shape).copy()

    def sample(self) -> np.ndarray:
        """Uniform where both bounds are finite, exponential/normal where one or none is
        (Gymnasium's rule)."""
        low, high = self.low.astype(np.float64), self.high.astype(np.float64)
        out = self._rng.normal(size=self.shape)
        bounded = np.isfinite(low) & np.isfinite(high)
        out[bounded] = self._rng.uniform(low[bounded], high[bounded])
        lower_only = np.isfinite(low) & ~np.isfinite(high)
        out[lower_only] = low[lower_only] + self._rng.exponential(size=lower_only.sum())
        upper_only = ~np.isfinite(low) & np.isfinite(high)
        out[upper_only] = high[upper_only] - self._rng.exponential(size=upper_only.sum())
        return out.astype(np.float32)

    def contains(self, x) -> bool:
        x = np.asarray(x)
        if x.shape != self.shape or not np.issubdtype(x.dtype, np.number):
            return False
        return bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, float32)"

    def __eq__(self, other):
        return (isinstance(other, Box) and other.shape == self.shape
                and np.array_equal(other.low, self.low) and np.array_equal(other.high, self.high))


class Batched(Space):
    """n values of one space (a vector env's actions): ``sample()`` gives an (n, ...) array."""

    def __init__(self, single: Space, n: int, seed=None):
        super().__init__((n, *single.shape), single.dtype, seed)
        self.single, self.n_envs = single, int(n)

    def seed(self, seed=None):
        self.single.seed(seed)
        return [seed]

    def sample(self) -> np.ndarray:
        return np.stack([np.asarray(self.single.sample()) for _ in range(self.n_envs)])

    def contains(self, x) -> bool:
        x = np.asarray(x)
        return x.shape[:1] == (self.n_envs,) and all(self.single.contains(v) for v in x)

    def __repr__(self):
        return f"Batched({self.single!r}, {self.n_envs})"


def from_description(d: dict, seed=None) -> Space:
    """The space of a gammarl environment (the extension's description of it)."""
    if d["kind"] == "discrete":
        return Discrete(d["n"], seed)
    shape = tuple(d["shape"])
    return Box(np.reshape(d["low"], shape), np.reshape(d["high"], shape), shape, seed)
