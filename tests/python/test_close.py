"""close() releases the native environments; using them afterwards is a clear error, and a
second close does nothing (Gymnasium's semantics)."""
import gc
import weakref

import numpy as np
import pytest

import gammarl


def test_env_close_releases_it_and_refuses_later_calls():
    env = gammarl.make("tetris")
    env.reset(seed=0)
    native = weakref.ref(env._env)
    env.close()
    gc.collect()
    assert native() is None  # the C++ environment is gone, not merely flagged
    with pytest.raises(RuntimeError, match="tetris: the environment is closed"):
        env.step(0)
    with pytest.raises(RuntimeError, match="closed"):
        env.reset(seed=0)
    with pytest.raises(RuntimeError, match="closed"):
        env.render()
    env.close()  # a second close is fine


def test_goal_env_compute_reward_after_close_raises():
    env = gammarl.make("reach-episodic")
    obs, info = env.reset(seed=0)
    env.close()
    with pytest.raises(RuntimeError, match="reach-episodic: the environment is closed"):
        env.compute_reward(info["achieved_goal"], info["desired_goal"], {})
    with pytest.raises(RuntimeError, match="closed"):
        env.compute_terminated(info["achieved_goal"], info["desired_goal"], {})


def test_env_closes_as_a_context_manager():
    with gammarl.make("CartPole-v1") as env:
        env.reset(seed=0)
        env.step(0)
    with pytest.raises(RuntimeError, match="closed"):
        env.step(0)


def test_vector_env_close_releases_it_and_refuses_later_calls():
    vec = gammarl.VectorEnv("CartPole-v1", num_envs=3, threads=2, seed=0)
    vec.reset()
    native = weakref.ref(vec._envs)
    assert not vec.closed
    vec.close()
    gc.collect()
    assert vec.closed and native() is None
    with pytest.raises(RuntimeError, match="VectorEnv\\('CartPole-v1'\\) is closed"):
        vec.step(np.zeros(3, np.int64))
    with pytest.raises(RuntimeError, match="closed"):
        vec.reset(seed=0)
    vec.close()  # a second close is fine
    with gammarl.VectorEnv("CartPole-v1", num_envs=2) as other:
        other.reset(seed=0)
    assert other.closed
