#!/usr/bin/env python3
"""How a Stable-Baselines3 user trains on a gammarl environment (not run in CI: SB3 and
gymnasium are not Debian packages; install them with pip where you have PyPI).

gammarl's environments already follow Gymnasium's API; SB3 checks for gymnasium's classes,
so a thin wrapper converts the spaces and subclasses gymnasium.Env:

    pip install stable-baselines3 gymnasium
    PYTHONPATH=build/python python3 examples/python/sb3_wrapper.py
"""
import gymnasium
import numpy as np
from stable_baselines3 import PPO

import gammarl


class GammarlGym(gymnasium.Env):
    metadata = {"render_modes": ["ansi"]}

    def __init__(self, name, **options):
        self.env = gammarl.make(name, **options)
        obs, act = self.env.observation_space, self.env.action_space
        self.observation_space = gymnasium.spaces.Box(obs.low, obs.high, obs.shape, np.float32)
        if isinstance(act, gammarl.spaces.Discrete):
            self.action_space = gymnasium.spaces.Discrete(act.n)
        else:
            self.action_space = gymnasium.spaces.Box(act.low, act.high, act.shape, np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return self.env.reset(seed=seed)

    def step(self, action):
        return self.env.step(action)

    def render(self):
        return self.env.render()


if __name__ == "__main__":
    model = PPO("MlpPolicy", GammarlGym("CartPole-v1"), gamma=0.99, verbose=1)
    model.learn(total_timesteps=20_000)
    # SB3 fixes gamma for a run; to use gammarl's adaptive discount in SB3 one would set
    # model.gamma (and the rollout buffer's) from gammarl.discount.make("adaptive") between
    # rollouts, measuring A(gamma_lo) and A(gamma_hi) with two value estimates.
