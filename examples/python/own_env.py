#!/usr/bin/env python3
"""Your own environment, written in Python, trained by gammarl's C++ PPO.

The environment below is CartPole written from scratch in plain Python: Gymnasium's API
(reset(seed=None) -> (obs, info), step(action) -> (obs, reward, terminated, truncated,
info), observation_space, action_space). It draws its start states from gammarl.Rng, the
generator of gammarl's own environments, and computes in float64 as the built-in
CartPole-v1 does, so with the same seed it plays exactly the built-in game (the test
tests/python/test_custom_env.py holds it to that). Any Gymnasium environment works the same
way: gammarl.train(env=gymnasium.make("...").unwrapped, ...), or a factory.

    PYTHONPATH=build/python python3 examples/python/own_env.py --steps 100000

It prints the run's summary and the mean return of its first and last 20 episodes.
"""
import argparse
import math
import tempfile

import numpy as np

import gammarl


class CartPole:
    """Gymnasium's CartPole-v1 dynamics (the constants of gymnasium's cartpole.py)."""

    gravity, mass_cart, mass_pole, half_length, force_mag = 9.8, 1.0, 0.1, 0.5, 10.0
    tau = 0.02
    theta_threshold = 12 * 2 * math.pi / 360
    x_threshold = 2.4

    def __init__(self):
        inf = np.finfo(np.float32).max
        high = np.array([2 * self.x_threshold, inf, 2 * self.theta_threshold, inf], np.float32)
        self.observation_space = gammarl.spaces.Box(-high, high)
        self.action_space = gammarl.spaces.Discrete(2)
        self.rng = gammarl.Rng(0)
        self.state = [0.0, 0.0, 0.0, 0.0]

    def reset(self, seed=None, options=None):
        if seed is not None:
            self.rng = gammarl.Rng(seed)
        self.state = [self.rng.uniform(-0.05, 0.05) for _ in range(4)]
        return np.array(self.state, np.float32), {}

    def step(self, action):
        x, x_dot, theta, theta_dot = self.state
        total_mass = self.mass_cart + self.mass_pole
        pole_mass_length = self.mass_pole * self.half_length
        force = self.force_mag if action == 1 else -self.force_mag
        cos_theta, sin_theta = math.cos(theta), math.sin(theta)
        temp = (force + pole_mass_length * theta_dot * theta_dot * sin_theta) / total_mass
        theta_acc = ((self.gravity * sin_theta - cos_theta * temp)
                     / (self.half_length * (4.0 / 3.0 - self.mass_pole * cos_theta * cos_theta
                                            / total_mass)))
        x_acc = temp - pole_mass_length * theta_acc * cos_theta / total_mass
        x += self.tau * x_dot
        x_dot += self.tau * x_acc
        theta += self.tau * theta_dot
        theta_dot += self.tau * theta_acc
        self.state = [x, x_dot, theta, theta_dot]
        terminated = (x < -self.x_threshold or x > self.x_threshold
                      or theta < -self.theta_threshold or theta > self.theta_threshold)
        return np.array(self.state, np.float32), 1.0, terminated, False, {}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=100_000, help="environment steps")
    parser.add_argument("--out", help="run folder (default: a temporary one)")
    args = parser.parse_args()
    out = args.out or tempfile.mkdtemp(prefix="gammarl-own-env-")
    summary = gammarl.train(env=CartPole, max_episode_steps=500, out=out, overrides={
        "run.algo": "ppo", "run.total_steps": args.steps, "discount.kind": "fixed",
        "discount.gamma": 0.99})
    returns = gammarl.read_run(out)["episodes"]["return"]
    print(f"trained {summary['env_steps']} steps in {summary['updates']} updates, "
          f"{summary['episodes']} episodes, run folder {out}")
    print(f"mean return: first 20 episodes {returns[:20].mean():.1f}, "
          f"last 20 {returns[-20:].mean():.1f}")


if __name__ == "__main__":
    main()
