"""gammarl.train(env=...): an environment written in Python, trained by the C++ learners."""
import os

import numpy as np
import pytest

import gammarl


@pytest.fixture(scope="module")
def cartpole_class(example):
    return example("python", "own_env").CartPole


def _text(path):
    with open(path) as f:
        return f.read()


def _tiny(source_dir):
    return os.path.join(source_dir, "tests", "fixtures", "tiny_ppo_cartpole.toml")


# The same float64 dynamics and the same generator: seed for seed the same episodes, and so
# the same updates. Two environment threads: the copies are stepped from the trainer's pool.
def test_a_python_cartpole_trains_exactly_as_the_built_in_one(tmp_path, source_dir, cartpole_class):
    sets = {"run.total_steps": 4096, "run.seed": 3, "run.env_threads": 2}
    builtin, own = tmp_path / "builtin", tmp_path / "own"
    gammarl.train(config=_tiny(source_dir), overrides=sets, out=str(builtin))
    summary = gammarl.train(config=_tiny(source_dir), overrides=sets, out=str(own),
                            env=cartpole_class, max_episode_steps=500)
    assert summary["finished"] and summary["env_steps"] == 4096
    assert 'env = "py:CartPole"' in _text(own / "config.toml")
    episodes = _text(own / "episodes.csv")
    assert len(episodes.splitlines()) > 50
    assert episodes == _text(builtin / "episodes.csv")
    assert _text(own / "updates.csv") == _text(builtin / "updates.csv")


def test_an_interrupted_python_env_run_resumes_exactly(tmp_path, source_dir, cartpole_class):
    sets = {"run.total_steps": 2048, "run.seed": 5}
    whole, part = tmp_path / "whole", tmp_path / "part"
    gammarl.train(config=_tiny(source_dir), overrides=sets, out=str(whole), env=cartpole_class,
                  max_episode_steps=500)
    gammarl.train(config=_tiny(source_dir), overrides=sets, out=str(part), env=cartpole_class,
                  max_episode_steps=500, _stop_after_updates=5)
    assert len(_text(part / "updates.csv").splitlines()) == 1 + 5
    assert gammarl.train(resume=str(part), env=cartpole_class, max_episode_steps=500)["finished"]
    assert _text(part / "episodes.csv") == _text(whole / "episodes.csv")
    assert _text(part / "updates.csv") == _text(whole / "updates.csv")
    # The trained policy of such a run loads with the environment given again.
    policy = gammarl.load_policy(str(part), env=cartpole_class)
    obs, _ = cartpole_class().reset(seed=0)
    assert policy.act(obs) in (0, 1)


class _Pendulumish:
    """A continuous-action environment: the action is a float32 array of the Box's size."""

    def __init__(self):
        self.observation_space = gammarl.spaces.Box(-np.ones(3), np.ones(3))
        self.action_space = gammarl.spaces.Box(-2.0, 2.0, (1,))
        self.t = 0

    def reset(self, seed=None, options=None):
        self.t = 0
        return np.zeros(3, np.float32), {}

    def step(self, action):
        assert isinstance(action, np.ndarray) and action.dtype == np.float32 and action.shape == (1,)
        self.t += 1
        obs = np.full(3, np.tanh(self.t / 10), np.float32)
        return obs, -float(action[0] ** 2), False, self.t >= 50, {}


def test_ppo_trains_a_continuous_python_env_with_its_gaussian_policy(tmp_path):
    out = tmp_path / "ppo"
    summary = gammarl.train(env=_Pendulumish, out=str(out), overrides={
        "run.algo": "ppo", "run.total_steps": 512, "ppo.num_envs": 2, "ppo.rollout_steps": 64})
    assert summary["finished"] and summary["env_steps"] == 512
    policy = gammarl.load_policy(str(out), env=_Pendulumish)
    action = policy.act(np.zeros(3, np.float32))
    assert action.dtype == np.float32 and action.shape == (1,) and -2.0 <= action[0] <= 2.0


def test_sac_trains_a_continuous_python_env_from_overrides_alone(tmp_path):
    out = tmp_path / "sac"
    summary = gammarl.train(env=_Pendulumish(), out=str(out), overrides={
        "run.algo": "sac", "run.total_steps": 300, "sac.learning_starts": 100,
        "sac.adapt_every": 100, "sac.hidden": [16, 16], "sac.batch_size": 32,
        "discount.kind": "fixed"})
    assert summary["finished"] and summary["env_steps"] == 300
    assert 'env = "py:_Pendulumish"' in _text(out / "config.toml")
    episodes = gammarl.read_run(str(out))["episodes"]
    assert np.all(episodes["length"] == 50) and np.all(episodes["return"] <= 0)


class _BadStep(_Pendulumish):
    def __init__(self, result):
        super().__init__()
        self.result = result

    def step(self, action):
        return self.result


class _Raises(_Pendulumish):
    def step(self, action):
        raise KeyError("the simulator went away")


@pytest.mark.parametrize("env, error, message", [
    (_BadStep((np.zeros(3), 0.0, False, {})), ValueError, r"step\(\) must return \(obs, reward"),
    (_BadStep((np.zeros(4), 0.0, False, False, {})), ValueError, "observation of 4 values"),
    (_Raises(), RuntimeError, "step\\(\\) raised KeyError: 'the simulator went away'"),
])
def test_a_broken_python_env_stops_the_run_with_its_error(tmp_path, env, error, message):
    with pytest.raises(error, match=message):
        gammarl.train(env=env, out=str(tmp_path / "run"), overrides={
            "run.algo": "sac", "run.total_steps": 200, "sac.learning_starts": 100})


def test_what_is_not_an_environment_is_refused(tmp_path):
    with pytest.raises(ValueError, match="expected an environment with Gymnasium's API"):
        gammarl.train(env=42, out=str(tmp_path / "a"))
    with pytest.raises(ValueError, match="observation_space must be a Box"):
        env = _Pendulumish()
        env.observation_space = gammarl.spaces.Discrete(3)
        gammarl.train(env=env, out=str(tmp_path / "b"))
    with pytest.raises(ValueError, match="give env= or overrides"):
        gammarl.train(env=_Pendulumish, out=str(tmp_path / "c"), overrides={"run.env": "chain"})


def test_an_unpicklable_env_trains_and_its_resume_is_refused(tmp_path, source_dir, cartpole_class):
    class Unpicklable(cartpole_class):
        def __init__(self):
            super().__init__()
            self.handle = (lambda: None)  # lambdas do not pickle

    out = tmp_path / "run"
    gammarl.train(config=_tiny(source_dir), out=str(out), env=Unpicklable,
                  max_episode_steps=500, overrides={"run.total_steps": 1024}, _stop_after_updates=3)
    with pytest.raises(ValueError, match="could not be pickled"):
        gammarl.train(resume=str(out), env=Unpicklable, max_episode_steps=500)
