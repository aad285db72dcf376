#!/usr/bin/env python3
"""Stable-Baselines3's PPO on a gammarl environment, its discount driven by a gammarl schedule
(gammarl.sb3.DiscountCallback). Needs stable-baselines3 and gymnasium, which Debian does not
package (pip where you have PyPI): with gymnasium installed, gammarl.make returns a
gymnasium.Env, which is what SB3 checks for. Not run in CI; the callback's logic is tested
without SB3 (tests/python/test_integrations.py).

    pip install stable-baselines3 gymnasium
    PYTHONPATH=build/python python3 examples/python/sb3_adaptive.py
"""
from stable_baselines3 import PPO

import gammarl
from gammarl.sb3 import DiscountCallback

if __name__ == "__main__":
    env = gammarl.make("CartPole-v1")
    model = PPO("MlpPolicy", env, verbose=1)
    schedule = gammarl.discount.make("adaptive", gamma_lo=0.5, gamma_hi=0.99)
    model.learn(total_timesteps=100_000, callback=DiscountCallback(schedule))
    print(f"gamma at the end: {model.gamma:.4f} (frozen: {schedule.frozen})")
