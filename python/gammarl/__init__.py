"""gammarl from Python: its environments with Gymnasium's API, its discount schedules for any
training loop, and its training runs (docs/python.md).

    import gammarl
    env = gammarl.make("tetris", width=10)
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    schedule = gammarl.discount.make("adaptive", gamma_lo=0.5)
    gammarl.train(config="configs/ppo/tetris.toml", overrides={"run.total_steps": 20000}, out="runs/t")
"""

from . import custom_env, discount, gym, spaces
from ._gammarl import Rng, UsageError
from .custom_env import register as register_env
from .env import Env, env_names, make
from .runs import Policy, load_policy, read_run, train
from .vector import VectorEnv

if gym.available():  # gymnasium.make("gammarl/tetris")
    gym.register_envs()

__all__ = ["Env", "Policy", "Rng", "UsageError", "custom_env", "gym", "register_env", "VectorEnv", "discount", "env_names", "load_policy",
           "make", "read_run", "spaces", "train"]
