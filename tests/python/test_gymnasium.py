"""Gymnasium interop (gammarl.gym), where gymnasium is importable. Debian does not package
gymnasium, so CI skips this file; docs/python.md records the version it last passed with
(PYTHONPATH with a gymnasium checkout and its dependencies)."""
import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import gammarl  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402


@pytest.mark.parametrize("name", ["tetris", "CartPole-v1", "Pendulum-v1", "reach-episodic", "chain"])
def test_every_environment_is_a_registered_gymnasium_env_that_passes_its_checker(name):
    env = gymnasium.make(f"gammarl/{name}")
    assert isinstance(env.unwrapped, gymnasium.Env)
    assert isinstance(env.action_space, (gymnasium.spaces.Discrete, gymnasium.spaces.Box))
    check_env(env.unwrapped, skip_render_check=True)
    assert isinstance(gammarl.make(name), gymnasium.Env)


def test_options_rendering_and_gymnasiums_wrappers():
    env = gymnasium.make("gammarl/tetris", width=8, render_mode="rgb_array")
    obs, _ = env.reset(seed=1)
    assert obs.shape == (2, 20, 8) and env.render().dtype == np.uint8
    stats = gymnasium.wrappers.RecordEpisodeStatistics(gymnasium.make("gammarl/CartPole-v1"))
    stats.reset(seed=0)
    while True:
        _, _, terminated, truncated, info = stats.step(stats.action_space.sample())
        if terminated or truncated:
            break
    assert info["episode"]["l"] == info["gammarl_episode"]["l"]
    assert float(info["episode"]["r"]) == info["gammarl_episode"]["r"]


def test_same_seed_same_episode_through_gymnasium_make():
    def rollout(seed):
        env = gymnasium.make("gammarl/CartPole-v1")
        out = [env.reset(seed=seed)[0]]
        for _ in range(40):
            obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            out.append(obs)
            if terminated or truncated:
                out.append(env.reset()[0])
        return np.concatenate(out)

    assert np.array_equal(rollout(5), rollout(5)) and not np.array_equal(rollout(5), rollout(6))


def test_a_gymnasium_env_trains_with_gammarls_ppo(tmp_path):
    summary = gammarl.train(env=lambda: gymnasium.make("CartPole-v1"), out=str(tmp_path / "run"),
                            overrides={"run.total_steps": 2048})
    assert summary["finished"] and summary["env_steps"] == 2048 and summary["episodes"] > 10
