"""train / load_policy / read_run on a tiny run."""
import os

import numpy as np
import pytest

import gammarl


def test_train_read_and_act(tmp_path, source_dir):
    config = os.path.join(source_dir, "tests", "fixtures", "tiny_ppo_cartpole.toml")
    out = tmp_path / "run"
    summary = gammarl.train(config=config, overrides={"run.total_steps": 1024}, out=str(out))
    assert summary["finished"] and summary["env_steps"] == 1024 and summary["updates"] == 8
    run = gammarl.read_run(str(out))
    episodes, updates = run["episodes"], run["updates"]
    assert len(updates["update"]) == 8 and updates["update"].dtype == np.int64
    assert len(episodes["return"]) == summary["episodes"]
    assert np.all(np.isfinite(updates["policy_loss"]))
    assert run["summary"] is not None and "env_steps = 1024" in run["summary"]
    policy = gammarl.load_policy(str(out))
    env = gammarl.make("CartPole-v1")
    obs, _ = env.reset(seed=0)
    action = policy.act(obs, greedy=True)
    assert isinstance(action, int) and env.action_space.contains(action)
    with pytest.raises(ValueError, match="observation of 3 values"):
        policy.act(np.zeros(3, np.float32))


def test_train_resume_extends_nothing_twice(tmp_path, source_dir):
    config = os.path.join(source_dir, "tests", "fixtures", "tiny_ppo_cartpole.toml")
    out = tmp_path / "run"
    gammarl.train(config=config, overrides={"run.total_steps": 512}, out=str(out))
    with pytest.raises(ValueError, match="already holds a run"):
        gammarl.train(config=config, out=str(out))
    assert gammarl.train(resume=str(out))["finished"]  # finished already: nothing to do
    with pytest.raises(ValueError, match="not a run folder"):
        gammarl.read_run(str(tmp_path))
    with pytest.raises(ValueError, match="not a run directory"):
        gammarl.load_policy(str(tmp_path))
